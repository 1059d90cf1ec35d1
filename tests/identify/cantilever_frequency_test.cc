// The clamped-free frequency equation with a tip body, against published roots.
#include "flexid/identify/cantilever_frequency.h"

#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

TEST(CantileverFrequency, BareCantileverRoots) {
  // 1 + cosh(l) cos(l) = 0: 1.875104, 4.694091, 7.854757 (Blevins, Formulas for natural frequency, table 8-1).
  const auto r = cantilever_frequency_parameters(0.0, 0.0, 3);
  EXPECT_NEAR(r[0], 1.8751041, 1e-6);
  EXPECT_NEAR(r[1], 4.6940911, 1e-6);
  EXPECT_NEAR(r[2], 7.8547574, 1e-6);
}

TEST(CantileverFrequency, TipMassRoots) {
  // Published roots: mu = 1: 1.247917, 4.031139; mu = 8.1: 0.774537, 3.941198;
  // mu = 1, j = 0.1: 1.195670, 2.505060. Printed to 7 digits: tolerance 1e-6.
  auto r = cantilever_frequency_parameters(1.0, 0.0, 2);
  EXPECT_NEAR(r[0], 1.247917, 1e-6);
  EXPECT_NEAR(r[1], 4.031139, 1e-6);
  r = cantilever_frequency_parameters(8.1, 0.0, 2);
  EXPECT_NEAR(r[0], 0.774537, 1e-6);
  EXPECT_NEAR(r[1], 3.941198, 1e-6);
  r = cantilever_frequency_parameters(1.0, 0.1, 2);
  EXPECT_NEAR(r[0], 1.195670, 1e-6);
  EXPECT_NEAR(r[1], 2.505060, 1e-6);
}

TEST(CantileverFrequency, SmallTipMassTendsToTheBareBeam) {
  const auto bare = cantilever_frequency_parameters(0.0, 0.0, 2);
  const auto tiny = cantilever_frequency_parameters(1e-9, 1e-12, 2);
  EXPECT_NEAR(tiny[0], bare[0], 1e-7);
  EXPECT_NEAR(tiny[1], bare[1], 1e-7);
  EXPECT_THROW(cantilever_frequency_parameters(-1.0, 0.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace flexid::identify
