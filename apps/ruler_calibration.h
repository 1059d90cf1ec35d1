// The planar calibration from two image points a known distance apart (a ruler, or the beam's own
// length from the clamp to the tip), with the scale's standard uncertainty.
#pragma once

#include <optional>

#include "flexid/tracker/calibration.h"

namespace flexid::app {

struct RulerInput {
  cv::Point2d p1_px, p2_px;       ///< the two points [px]
  double distance_m = 0.0;        ///< their distance in the beam's plane [m], > 0
  double point_std_px = 0.5;      ///< standard uncertainty of each coordinate of each point [px], >= 0
  double distance_std_m = 0.0;    ///< standard uncertainty of distance_m [m], >= 0
  std::optional<cv::Point2d> origin_px;  ///< the world origin; default p1_px
  std::optional<double> x_axis_deg;  ///< world +x, counter-clockwise from image +u; default: from p1 towards p2
};

struct RulerCalibration {
  tracker::PlanarCalibration planar;
  double length_px = 0.0;          ///< |p2 - p1|
  double scale_std_m_per_px = 0.0;  ///< standard uncertainty of planar.metres_per_px
};

/// s = D / L with L = |p2 - p1|. First-order propagation with the four coordinates independent, each
/// of standard uncertainty sigma: dL/du1 = -(u2-u1)/L, ... so var(L) = 2 sigma^2 whatever the
/// direction, and (std s / s)^2 = 2 sigma^2 / L^2 + (std D / D)^2.
/// Throws std::invalid_argument (message starting with the option it concerns: --points,
/// --distance-m, --point-std-px, --distance-std-m, --origin, --x-axis-deg) when the points coincide
/// or are not finite, or a value is out of range.
RulerCalibration calibration_from_points(const RulerInput& in);

/// "U,V" -> the point; std::nullopt unless it is exactly two finite numbers separated by a comma.
std::optional<cv::Point2d> parse_pixel_pair(const std::string& text);

}  // namespace flexid::app
