// Gauss–Legendre quadrature on [0, 1].
#pragma once

#include <array>
#include <stdexcept>
#include <string>

namespace flexid::ancf {

/// An n-point Gauss–Legendre rule on [0, 1] (n = 1..5): exact for polynomials of degree 2n - 1.
struct GaussRule {
  int n = 0;
  std::array<double, 5> xi{};      ///< points in [0, 1]
  std::array<double, 5> weight{};  ///< weights, summing to 1

  static GaussRule points(int n) {
    // Points and weights on [-1, 1] (Abramowitz & Stegun, table 25.4), mapped to [0, 1].
    static constexpr double p[5][5] = {
        {0.0},
        {-0.5773502691896257645, 0.5773502691896257645},
        {-0.7745966692414833770, 0.0, 0.7745966692414833770},
        {-0.8611363115940525752, -0.3399810435848562648, 0.3399810435848562648, 0.8611363115940525752},
        {-0.9061798459386639928, -0.5384693101056830910, 0.0, 0.5384693101056830910,
         0.9061798459386639928}};
    static constexpr double w[5][5] = {
        {2.0},
        {1.0, 1.0},
        {0.5555555555555555556, 0.8888888888888888889, 0.5555555555555555556},
        {0.3478548451374538574, 0.6521451548625461426, 0.6521451548625461426, 0.3478548451374538574},
        {0.2369268850561890875, 0.4786286704993664680, 0.5688888888888888889, 0.4786286704993664680,
         0.2369268850561890875}};
    if (n < 1 || n > 5) throw std::invalid_argument("Gauss rule: 1 to 5 points, not " + std::to_string(n));
    GaussRule r;
    r.n = n;
    for (int i = 0; i < n; ++i) {
      r.xi[i] = 0.5 * (p[n - 1][i] + 1.0);
      r.weight[i] = 0.5 * w[n - 1][i];
    }
    return r;
  }
};

}  // namespace flexid::ancf
