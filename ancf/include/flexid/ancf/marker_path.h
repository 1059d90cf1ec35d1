// The simulated path of the tracked marker point.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace flexid::ancf {

/// The marker's position [m] and velocity [m/s] in the world frame, D coordinates (2 for the planar
/// beam: x, y; 3 for the plate: x, y, z), sampled every output step from t = 0. T is the scalar of the
/// simulation (double, or a Jet carrying the derivatives with respect to its Parameters).
template <typename T, int D>
struct MarkerPath {
  using Point = Eigen::Matrix<T, D, 1>;
  std::vector<double> t_s;
  std::vector<Point> position_m;
  std::vector<Point> velocity_m_s;
  size_t size() const { return t_s.size(); }
};

}  // namespace flexid::ancf
