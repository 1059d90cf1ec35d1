#include "flexid/tracker/stereo_track.h"

#include <algorithm>
#include <stdexcept>

#include "flexid/tracker/disk_image.h"
#include "flexid/tracker/triangulation.h"

namespace flexid::tracker {

StereoPoint triangulate_target(const PerspectiveCamera& c1, const PerspectiveCamera& c2, cv::Point2d uv1, cv::Point2d uv2,
                               const StereoTrackOptions& o) {
  StereoPoint p;
  p.uv1 = uv1, p.uv2 = uv2;
  Triangulation t = triangulate(c1, c2, uv1, uv2);
  if (o.disk_radius_m > 0)
    for (int round = 0; round < o.correction_rounds; ++round) {
      const Disk disk{t.world_m, o.disk_normal, o.disk_radius_m};
      p.correction1 = disk_image_offset(c1, disk);
      p.correction2 = disk_image_offset(c2, disk);
      t = triangulate(c1, c2, uv1 - p.correction1, uv2 - p.correction2);
    }
  p.found = true;
  p.world_m = t.world_m;
  p.reprojection_px = t.reprojection_rms_px;
  return p;
}

std::vector<StereoPoint> triangulate_tracks(const Track& t1, const Track& t2, const PerspectiveCamera& c1, const PerspectiveCamera& c2,
                                            const StereoTrackOptions& o) {
  if (t1.rows.size() != t2.rows.size())
    throw std::invalid_argument("the two tracks have " + std::to_string(t1.rows.size()) + " and " + std::to_string(t2.rows.size()) +
                                " frames; a stereo track needs synchronous footage");
  std::vector<StereoPoint> out(t1.rows.size());
  for (size_t i = 0; i < out.size(); ++i) {
    if (t1.rows[i].empty() || t2.rows[i].empty()) continue;
    const TrackPoint& a = t1.rows[i][0];
    const TrackPoint& b = t2.rows[i][0];
    if (!a.found || !b.found) continue;
    try {
      out[i] = triangulate_target(c1, c2, a.uv, b.uv, o);
      out[i].quality = std::min(a.quality, b.quality);
    } catch (const std::invalid_argument&) {
      out[i] = StereoPoint{};  // no point from these two pixels: lost
    }
  }
  return out;
}

}  // namespace flexid::tracker
