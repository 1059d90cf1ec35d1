// Cubic Hermite shape functions of the planar ANCF beam element (the paper's eq. 6).
#pragma once

#include <array>

namespace flexid::ancf {

/// The four shape functions s_k of an element of length l at xi = x / l in [0, 1], and their
/// derivatives with respect to the material coordinate x (not xi): r(x) = sum_k s_k(x) e_k with
/// e = (r_0, r_0', r_l, r_l'), the end positions and slope vectors.
///   s1 = 1 - 3 xi^2 + 2 xi^3,   s2 = l (xi - 2 xi^2 + xi^3),
///   s3 = 3 xi^2 - 2 xi^3,       s4 = l (xi^3 - xi^2).
struct HermiteShape {
  std::array<double, 4> s;    ///< s_k
  std::array<double, 4> ds;   ///< d s_k / dx [1/m]
  std::array<double, 4> d2s;  ///< d^2 s_k / dx^2 [1/m^2]

  static HermiteShape at(double xi, double l) {
    const double x2 = xi * xi, x3 = x2 * xi;
    HermiteShape h;
    h.s = {1 - 3 * x2 + 2 * x3, l * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, l * (x3 - x2)};
    h.ds = {(-6 * xi + 6 * x2) / l, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / l, 3 * x2 - 2 * xi};
    h.d2s = {(-6 + 12 * xi) / (l * l), (-4 + 6 * xi) / l, (6 - 12 * xi) / (l * l), (6 * xi - 2) / l};
    return h;
  }
};

}  // namespace flexid::ancf
