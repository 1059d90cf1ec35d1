// A world point from its footage pixels in the two cameras of a stereo pair.
#pragma once

#include <opencv2/core.hpp>

#include "flexid/tracker/perspective_camera.h"

namespace flexid::tracker {

struct Triangulation {
  cv::Point3d world_m;               ///< the point, world frame [m]
  double reprojection_rms_px = 0.0;  ///< RMS over the four pixel coordinates of |project(world) - pixel| [px]
  int iterations = 0;                ///< Gauss-Newton steps taken
};

/// The world point seen at footage pixel px1 by camera 1 and px2 by camera 2. The pixels are
/// undistorted (each camera's lens model) and triangulated linearly (cv::triangulatePoints, the DLT
/// on the normalised image coordinates); then Gauss-Newton on the four pixel residuals
/// project_k(X) - px_k with PerspectiveCamera's exact Jacobian (distortion included) until a step is
/// below 1e-12 m (at most 20 steps): the maximum-likelihood point for equal, isotropic pixel noise.
/// Throws std::invalid_argument when the rays are parallel or the point lies behind a camera.
Triangulation triangulate(const PerspectiveCamera& camera1, const PerspectiveCamera& camera2, cv::Point2d px1, cv::Point2d px2);

}  // namespace flexid::tracker
