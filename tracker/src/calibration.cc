#include "flexid/tracker/calibration.h"

#include <cmath>
#include <stdexcept>

namespace flexid::tracker {

void PlanarCalibration::validate() const {
  if (!(std::isfinite(metres_per_px) && metres_per_px > 0.0))
    throw std::invalid_argument("metres_per_px must be a positive number");
  if (!std::isfinite(origin_px.x) || !std::isfinite(origin_px.y) || !std::isfinite(x_axis_deg))
    throw std::invalid_argument("origin_px and x_axis_deg must be finite");
}

cv::Point2d PlanarCalibration::world_to_pixel(const cv::Point2d& p) const {
  const double a = x_axis_deg * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  return {origin_px.x + (p.x * c - p.y * s) / metres_per_px, origin_px.y - (p.x * s + p.y * c) / metres_per_px};
}

cv::Point2d PlanarCalibration::pixel_to_world(const cv::Point2d& uv) const {
  const double a = x_axis_deg * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  const double du = (uv.x - origin_px.x) * metres_per_px, dv = -(uv.y - origin_px.y) * metres_per_px;
  // (du, dv) = R(a) (x, y): invert the rotation.
  return {c * du + s * dv, -s * du + c * dv};
}

}  // namespace flexid::tracker
