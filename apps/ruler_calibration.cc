#include "ruler_calibration.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexid::app {

namespace {
bool finite(const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); }
}  // namespace

std::optional<cv::Point2d> parse_pixel_pair(const std::string& text) {
  double u = 0, v = 0;
  char tail = 0;
  int used = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%n%c", &u, &v, &used, &tail) != 2) return std::nullopt;
  if (static_cast<size_t>(used) != text.size() || !std::isfinite(u) || !std::isfinite(v)) return std::nullopt;
  return cv::Point2d(u, v);
}

RulerCalibration calibration_from_points(const RulerInput& in) {
  if (!finite(in.p1_px) || !finite(in.p2_px)) throw std::invalid_argument("--points: the points must be finite pixel positions");
  if (!(in.distance_m > 0) || !std::isfinite(in.distance_m))
    throw std::invalid_argument("--distance-m: must be the points' distance in metres (> 0)");
  if (!(in.point_std_px >= 0) || !std::isfinite(in.point_std_px))
    throw std::invalid_argument("--point-std-px: must be a number of pixels >= 0");
  if (!(in.distance_std_m >= 0) || !std::isfinite(in.distance_std_m))
    throw std::invalid_argument("--distance-std-m: must be a number of metres >= 0");
  if (in.origin_px && !finite(*in.origin_px)) throw std::invalid_argument("--origin: must be a finite pixel position");
  if (in.x_axis_deg && !std::isfinite(*in.x_axis_deg)) throw std::invalid_argument("--x-axis-deg: must be a finite angle");
  const double length = std::hypot(in.p2_px.x - in.p1_px.x, in.p2_px.y - in.p1_px.y);
  // Below a hundredth of a pixel the two clicks are the same point: the scale would be meaningless.
  if (!(length >= 0.01))
    throw std::invalid_argument("--points: the two points are the same (" + std::to_string(length) +
                                " px apart); give two points the distance apart, e.g. the clamp and the tip");
  RulerCalibration r;
  r.length_px = length;
  r.planar.metres_per_px = in.distance_m / length;
  r.planar.origin_px = in.origin_px ? *in.origin_px : in.p1_px;
  // Image v runs down: the angle counter-clockwise on the screen is atan2(-(v2 - v1), u2 - u1).
  r.planar.x_axis_deg = in.x_axis_deg ? *in.x_axis_deg
                                      : std::atan2(-(in.p2_px.y - in.p1_px.y), in.p2_px.x - in.p1_px.x) * 180.0 / M_PI;
  const double rel_len = std::sqrt(2.0) * in.point_std_px / length, rel_d = in.distance_std_m / in.distance_m;
  r.scale_std_m_per_px = r.planar.metres_per_px * std::hypot(rel_len, rel_d);
  r.planar.validate();
  return r;
}

}  // namespace flexid::app
