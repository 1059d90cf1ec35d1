// A measured marker path, as a fit reads it.
#pragma once

#include <cstddef>
#include <vector>

namespace flexid::identify {

/// The valid frames of a track (quality > 0), times increasing [s], and what was measured in each:
/// world coordinates of interface.md [m] (z_m empty: a 2D track, the beam's x-y plane), and/or the
/// target's pixel position in a perspective camera (u_px, v_px; empty when not used). Which of them a
/// fit compares with is its Observation's choice (observation.h).
struct MeasuredPath {
  std::vector<double> t_s;
  std::vector<double> x_m;
  std::vector<double> y_m;
  std::vector<double> z_m;
  std::vector<double> u_px;
  std::vector<double> v_px;
  size_t size() const { return t_s.size(); }
};

}  // namespace flexid::identify
