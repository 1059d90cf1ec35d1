// The paper's eq. (2) and eq. (4) on the paper's own numbers.
#include "flexid/identify/material.h"

#include <cmath>

#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

TEST(Rayleigh, PaperNumbers) {
  // omega1 = 6.7, omega2 = 33 rad/s, zeta1 = zeta2 = 0.002 (section 4). By eq. (4):
  // alpha = 2*6.7*33*0.002*(33-6.7)/(33^2-6.7^2) = 0.022266, beta = 2*0.002*(33-6.7)/(33^2-6.7^2) = 1.0075e-4.
  // The paper prints beta = 1e-5 s: a factor 10 off its own formula (docs/identification.md).
  const Rayleigh r = rayleigh_from_two_modes(6.7, 0.002, 33.0, 0.002);
  EXPECT_NEAR(r.alpha_per_s, 0.0223, 5e-5);
  EXPECT_NEAR(r.beta_s, 1.01e-4, 5e-7);
  // The two ratios are reproduced.
  EXPECT_NEAR(r.alpha_per_s / (2 * 6.7) + r.beta_s * 6.7 / 2, 0.002, 1e-15);
  EXPECT_NEAR(r.alpha_per_s / (2 * 33.0) + r.beta_s * 33.0 / 2, 0.002, 1e-15);
}

TEST(YoungsModulus, PaperBeamFromFirstFrequency) {
  // d = 1 mm, L = 0.4 m, rho = 7850, f1 = 4.315 Hz, bare cantilever (beta L = 1.8751):
  // E = w^2 rho A L^4 / (lambda^4 I) = w^2 rho 16 L^4 / (lambda^4 d^2) = 191.2 GPa (the paper says 200 GPa).
  const double d = 1e-3, A = M_PI * d * d / 4, I = M_PI * std::pow(d, 4) / 64, w = 2 * M_PI * 4.315;
  const double E = youngs_modulus_from_frequency(w, 1.8751040687, 7850, A, 0.4, I);
  const double expected = w * w * 7850 * 16 * std::pow(0.4, 4) / (std::pow(1.8751040687, 4) * d * d);
  EXPECT_NEAR(E, expected, 1e-9 * expected);
  EXPECT_NEAR(E / 1e9, 191.18, 0.01);
}

}  // namespace
}  // namespace flexid::identify
