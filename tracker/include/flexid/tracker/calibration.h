// Pixels to metres: the planar calibration of interface.md.
#pragma once

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// World (x, y) in the beam's plane [m] to the image (u right, v down, pixel centres at integers):
///   u = u0 + (x cos a - y sin a) / s,   v = v0 - (x sin a + y cos a) / s,
/// with (u0, v0) = origin_px, s = metres_per_px and a = x_axis_deg (world +x counter-clockwise from +u).
struct PlanarCalibration {
  cv::Point2d origin_px{0.0, 0.0};
  double metres_per_px = 1.0;
  double x_axis_deg = 0.0;

  /// Throws std::invalid_argument when the scale is not a positive finite number.
  void validate() const;
  cv::Point2d world_to_pixel(const cv::Point2d& xy_m) const;
  cv::Point2d pixel_to_world(const cv::Point2d& uv_px) const;
};

}  // namespace flexid::tracker
