#include "track_stereo.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <sstream>

#include "calibration_yaml.h"
#include "flexid/tracker/stereo_track.h"
#include "input_error.h"

namespace flexid::app {

namespace {

// The stereo calibration, or why this one is none.
tracker::CameraCalibration stereo_calibration(const TrackArgs& a) {
  if (a.calibration.empty())
    throw InputError("--calibration", "two footage paths (" + a.video + ", " + a.video2 +
                                          ") need a stereo calibration: --calibration STEREO.yaml with two cameras "
                                          "(flexid calibrate --stereo)");
  tracker::CameraCalibration c = read_calibration(a.calibration);
  if (c.cameras.size() != 2)
    throw InputError(a.calibration, std::string("holds ") + (c.cameras.empty() ? "a planar calibration" : "one camera") +
                                        ", and `flexid track` was given two footage paths: two cameras need a stereo calibration "
                                        "('cameras:' with two entries, from flexid calibrate --stereo)");
  return c;
}

// One camera's options: the shared ones, and its own seed (the first --seed is camera 1's, the second camera 2's).
std::pair<tracker::TrackingOptions, tracker::TrackingOptions> per_camera_options(const TrackArgs& a) {
  if (a.targets != 1) throw InputError("--targets", "two cameras follow one target (TRACK.csv's u2_px, v2_px are camera 2's)");
  if (!a.roi.empty()) throw InputError("--roi", "applies to one camera's image; with two cameras give --seed U1,V1 --seed U2,V2");
  if (!a.seeds.empty() && a.seeds.size() != 2)
    throw InputError("--seed", "with two cameras give two: the first in camera 1's image, the second in camera 2's");
  if (a.method == "template" && a.seeds.empty()) throw InputError("--method template", "needs --seed U1,V1 --seed U2,V2 (one per camera)");
  TrackArgs one = a;
  one.seeds.clear();
  tracker::TrackingOptions o1 = a.seeds.empty() ? tracking_options(one) : tracker::TrackingOptions{};
  tracker::TrackingOptions o2 = o1;
  if (!a.seeds.empty()) {
    one.seeds = {a.seeds[0]};
    o1 = tracking_options(one);
    one.seeds = {a.seeds[1]};
    o2 = tracking_options(one);
  }
  return {o1, o2};
}

// Camera 2 on a second thread (its own decoding thread besides), camera 1 here.
std::pair<tracker::Track, tracker::Track> track_both(const TrackArgs& a, const tracker::TrackingOptions& o1,
                                                     const tracker::TrackingOptions& o2) {
  TrackArgs second = a;
  second.video = a.video2;
  second.progress = false;
  second.on_frame = nullptr;
  auto future2 = std::async(std::launch::async, [second, o2] { return track_or_explain(second, o2); });
  tracker::Track t1;
  try {
    t1 = track_or_explain(a, o1);
  } catch (...) {
    future2.wait();
    throw;
  }
  return {std::move(t1), future2.get()};
}

void check_size(const tracker::Track& t, const tracker::PerspectiveCamera& c, const std::string& video, const std::string& cal, int k) {
  if (c.image_size.width > 0 && (c.image_size.width != t.info.width || c.image_size.height != t.info.height))
    throw InputError(video, "is " + std::to_string(t.info.width) + " x " + std::to_string(t.info.height) + " px, but camera " +
                                std::to_string(k) + " of " + cal + " was calibrated at " + std::to_string(c.image_size.width) + " x " +
                                std::to_string(c.image_size.height) + " px");
}

// Equal rates and lengths (or, with --partial, the common frames); returns the warning, if any.
std::string check_pair(const TrackArgs& a, tracker::Track& t1, tracker::Track& t2) {
  if (std::abs(t1.fps - t2.fps) > 1e-9 * t1.fps)
    throw InputError(a.video2, "runs at " + std::to_string(t2.fps) + " fps and " + a.video + " at " + std::to_string(t1.fps) +
                                   " fps: the two recordings must be frame-synchronous (--fps F sets both)");
  const size_t n1 = t1.rows.size(), n2 = t2.rows.size();
  if (n1 == n2) return "";
  const std::string what = a.video + " has " + std::to_string(n1) + " frames and " + a.video2 + " " + std::to_string(n2);
  if (!a.partial) throw InputError(n1 < n2 ? a.video : a.video2, what + ": the two recordings must be frame-synchronous (--partial keeps the common frames)");
  const size_t n = std::min(n1, n2);
  for (tracker::Track* t : {&t1, &t2}) {
    t->rows.resize(n);
    t->repeated.resize(n);
  }
  return what + "; wrote the first " + std::to_string(n) + " (--partial)";
}

std::string cell(const char* f, double x) {
  char b[40];
  std::snprintf(b, sizeof b, f, x == 0 ? 0.0 : x);
  return b;
}

std::string stereo_csv(const std::vector<tracker::StereoPoint>& pts, const tracker::Track& t1, const tracker::Track& t2) {
  std::ostringstream out;
  out << "frame,t_s,u_px,v_px,x_m,y_m,quality,z_m,u2_px,v2_px,reprojection_px,repeated\n";
  for (size_t i = 0; i < pts.size(); ++i) {
    const tracker::StereoPoint& p = pts[i];
    out << i << cell(",%.9f", static_cast<double>(i) / t1.fps);
    if (p.found)
      out << cell(",%.5f", p.uv1.x) << cell(",%.5f", p.uv1.y) << cell(",%.9f", p.world_m.x) << cell(",%.9f", p.world_m.y)
          << cell(",%.4f", p.quality) << cell(",%.9f", p.world_m.z) << cell(",%.5f", p.uv2.x) << cell(",%.5f", p.uv2.y)
          << cell(",%.5f", p.reprojection_px);
    else
      out << ",,,,,0,,,,";
    const bool rep = (i < t1.repeated.size() && t1.repeated[i]) || (i < t2.repeated.size() && t2.repeated[i]);
    out << (rep ? ",1\n" : ",0\n");
  }
  return out.str();
}

std::string stereo_summary(const std::vector<tracker::StereoPoint>& pts, bool corrected) {
  long found = 0;
  double worst = 0, sum2 = 0, corr = 0;
  for (const tracker::StereoPoint& p : pts) {
    if (!p.found) continue;
    ++found;
    worst = std::max(worst, p.reprojection_px);
    sum2 += p.reprojection_px * p.reprojection_px;
    corr = std::max({corr, cv::norm(p.correction1), cv::norm(p.correction2)});
  }
  std::ostringstream s;
  s << "flexid track: stereo: triangulated in " << found << " of " << pts.size() << " frames";
  if (found) s << ", reprojection RMS " << cell("%.4f", std::sqrt(sum2 / found)) << " px (worst " << cell("%.4f", worst) << " px)";
  if (corrected) s << "; oblique-disk correction up to " << cell("%.4f", corr) << " px";
  return s.str();
}

}  // namespace

TrackResult stereo_track_to_csv(const TrackArgs& a) {
  if (a.target_ring_given && !(a.target_diameter_m > 0))
    throw InputError("--target-ring", "has no effect without --target-diameter-m (the target whose oblique image is corrected)");
  const tracker::CameraCalibration cal = stereo_calibration(a);
  const auto [o1, o2] = per_camera_options(a);
  auto [t1, t2] = track_both(a, o1, o2);
  check_size(t1, cal.cameras[0], a.video, a.calibration, 1);
  check_size(t2, cal.cameras[1], a.video2, a.calibration, 2);
  const std::string warning = check_pair(a, t1, t2);
  tracker::StereoTrackOptions so;
  if (a.target_diameter_m > 0) so.disk_radius_m = 0.5 * a.target_diameter_m * (1.0 - a.target_ring);
  const std::vector<tracker::StereoPoint> pts = tracker::triangulate_tracks(t1, t2, cal.cameras[0], cal.cameras[1], so);
  TrackResult r;
  r.csv = stereo_csv(pts, t1, t2);
  std::ostringstream msg;
  msg << t1.brief_report("flexid track: camera 1: ") << "\n" << t2.brief_report("flexid track: camera 2: ") << "\n"
      << stereo_summary(pts, so.disk_radius_m > 0);
  for (const auto& [t, video] : {std::pair{&t1, a.video}, std::pair{&t2, a.video2}})
    if (!t->damage.empty()) msg << "\nflexid track: warning: " << video << ": " << t->damage << " (--partial)";
  if (!warning.empty()) msg << "\nflexid track: warning: " << warning;
  r.summary = msg.str();
  return r;
}

}  // namespace flexid::app
