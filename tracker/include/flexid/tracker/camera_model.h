// The camera model: the planar calibration of interface.md, optionally behind an OpenCV lens model
// (camera_matrix, dist_coeffs) from a checkerboard calibration.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "flexid/tracker/calibration.h"

namespace flexid::tracker {

/// OpenCV's pinhole camera with lens distortion (k1 k2 p1 p2 [k3 ...]). "Ideal" pixels are where an
/// undistorted camera with the same camera matrix would see a point.
struct LensModel {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  std::vector<double> dist_coeffs;  ///< 4, 5, 8, 12 or 14 numbers (OpenCV's order)

  /// Throws std::invalid_argument for a singular matrix or a wrong number of coefficients.
  void validate() const;
  /// Footage pixel -> ideal pixel (iterated to 1e-12 px).
  cv::Point2d undistort(cv::Point2d distorted_px) const;
  /// Ideal pixel -> footage pixel.
  cv::Point2d distort(cv::Point2d ideal_px) const;
};

/// Footage pixel <-> world metres: undistort (when a lens model is present), then the planar map
/// (whose origin_px is then in ideal pixels).
struct CameraCalibration {
  PlanarCalibration planar;
  std::optional<LensModel> lens;

  cv::Point2d image_to_world(cv::Point2d uv_px) const;
  cv::Point2d world_to_image(cv::Point2d xy_m) const;
};

}  // namespace flexid::tracker
