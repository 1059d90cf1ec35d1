// A target's 3D path from two synchronous tracks, one per camera of a stereo pair.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "flexid/tracker/perspective_camera.h"
#include "flexid/tracker/track_footage.h"

namespace flexid::tracker {

struct StereoTrackOptions {
  /// > 0: the radius of the light disk the tracker centres on [m]; each view's pixel is then
  /// corrected for the oblique image of the disk (disk_image_offset) before the last triangulation.
  double disk_radius_m = 0.0;
  cv::Vec3d disk_normal{0, 0, 1};  ///< the disk's normal in the world (the structure's plane at rest: z)
  int correction_rounds = 3;       ///< offset at the latest point, re-triangulate; repeated this often
};

/// One frame of the stereo track.
struct StereoPoint {
  bool found = false;               ///< found in both views (and triangulated)
  cv::Point3d world_m;              ///< the triangulated point [m]
  cv::Point2d uv1, uv2;             ///< the tracked footage pixels in camera 1 and camera 2
  double reprojection_px = 0.0;     ///< the triangulation's RMS reprojection error (of the corrected pixels)
  cv::Point2d correction1, correction2;  ///< the disk offsets subtracted from uv1, uv2 (0 without correction) [px]
  double quality = 0.0;             ///< the lower of the two views' qualities (0 when lost)
};

/// The point seen at uv1 and uv2: triangulate(); with options.disk_radius_m > 0, the disk's image
/// offset in each view at the current point is subtracted from the tracked pixels and the point
/// triangulated again, correction_rounds times (the offset depends only weakly on the point: each
/// round moves it by a fraction of the offset's change over the last step). Throws
/// std::invalid_argument like triangulate().
StereoPoint triangulate_target(const PerspectiveCamera& camera1, const PerspectiveCamera& camera2, cv::Point2d uv1, cv::Point2d uv2,
                               const StereoTrackOptions& options);

/// Frame by frame over target 0 of each track: a frame lost in either view is lost (found false);
/// a frame whose triangulation fails (rays parallel, behind a camera) is lost too. The tracks must
/// have as many rows (std::invalid_argument otherwise).
std::vector<StereoPoint> triangulate_tracks(const Track& track1, const Track& track2, const PerspectiveCamera& camera1,
                                            const PerspectiveCamera& camera2, const StereoTrackOptions& options);

}  // namespace flexid::tracker
