// Damping-ratio relations on the paper's numbers and on exactly damped oscillators.
#include "flexid/identify/log_decrement.h"

#include <cmath>

#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

TEST(LogDecrement, PaperDelta1) {
  // Section 2.2: Delta_1 = (A_n / A_1)^(1/(n-1)) = 0.987, so delta_1 = -ln 0.987 = 0.013085 and
  // zeta_1 = 0.013085 / (2 pi) = 0.0020826 (~0.00208). At this damping the exact, the small-damping
  // and the paper's printed forms agree to 3 significant digits; the printed one is 0.1 % low.
  const double delta = -std::log(0.987);
  EXPECT_NEAR(delta, 0.0130852, 1e-7);
  EXPECT_NEAR(zeta_from_log_decrement(delta), 0.00208, 5e-6);
  EXPECT_NEAR(zeta_small_damping(delta), 0.00208, 5e-6);
  EXPECT_NEAR(zeta_paper_printed(delta), 0.00208, 5e-6);
  // Exact vs small-damping: relative difference (delta/2pi)^2 / 2 = 2.2e-6.
  EXPECT_NEAR(zeta_small_damping(delta) / zeta_from_log_decrement(delta) - 1, 0.5 * std::pow(delta / (2 * M_PI), 2), 1e-9);
  // The printed form is off by a factor (1 + delta/2pi)^(-1/2) = 1 - 0.104 %.
  EXPECT_NEAR(zeta_paper_printed(delta) / zeta_small_damping(delta), 1 / std::sqrt(1 + delta / (2 * M_PI)), 1e-15);
}

TEST(LogDecrement, ExactRelationAtLargeDamping) {
  // x = e^{-zeta wn t} cos(wd t): peaks one damped period 2 pi / wd apart have the ratio
  // e^{zeta wn 2 pi / wd} = e^delta. zeta = 0.3: the forms differ visibly.
  const double zeta = 0.3, wn = 10.0, wd = wn * std::sqrt(1 - zeta * zeta);
  const double delta = zeta * wn * 2 * M_PI / wd;
  EXPECT_NEAR(log_decrement_from_zeta(zeta), delta, 1e-14);
  EXPECT_NEAR(zeta_from_log_decrement(delta), zeta, 1e-14);
  EXPECT_GT(std::abs(zeta_small_damping(delta) - zeta), 0.01);
  EXPECT_GT(std::abs(zeta_paper_printed(delta) - zeta), 0.02);
  // Eq. (5) over n peaks and the plate formula of section 5.2 on the exact peak sequence.
  const double t1 = 0.37, T = 2 * M_PI / wd;
  const int n = 6;
  const double a1 = std::exp(-zeta * wn * t1), an = std::exp(-zeta * wn * (t1 + (n - 1) * T));
  EXPECT_NEAR(log_decrement_two_peaks(a1, an, n), delta, 1e-12);
  EXPECT_NEAR(zeta_plate_formula(a1, an, wn, t1, t1 + (n - 1) * T), zeta, 1e-12);
}

TEST(LogDecrement, PeakRegressionOnSampledTrace) {
  // A sampled damped cosine (200 samples per period): the half-cycle peaks' regression recovers
  // delta to 1e-4 (the sub-sample parabola's bias is a constant factor on every height).
  Signal s;
  const double fs = 1000, f = 5.0, zeta = 0.01, wn = 2 * M_PI * f, wd = wn * std::sqrt(1 - zeta * zeta);
  for (int i = 0; i < 10000; ++i) {
    const double t = i / fs;
    s.t_s.push_back(t);
    s.frame.push_back(i);
    s.value.push_back(std::exp(-zeta * wn * t) * std::cos(wd * t + 0.4));
  }
  const SignalLayout L = analyse_layout(s);
  const std::vector<Peak> pk = find_half_cycle_peaks(s, L, s.value, wd / (2 * M_PI), 0.0);
  EXPECT_GE(pk.size(), 95u);
  const DecrementResult r = log_decrement_from_peaks(pk, wd / (2 * M_PI), wn);
  const double delta = log_decrement_from_zeta(zeta);
  EXPECT_NEAR(r.log_decrement, delta, 1e-4 * delta);
  EXPECT_NEAR(r.zeta, zeta, 1e-4 * zeta);
  EXPECT_NEAR(r.log_decrement_two_peaks, delta, 1e-3 * delta);
  EXPECT_NEAR(r.zeta_plate_formula, zeta, 1e-3 * zeta);
  ASSERT_FALSE(r.cycles.empty());
  for (const CycleDecrement& c : r.cycles) {
    EXPECT_NEAR(c.log_decrement, delta, 2e-3 * delta);
    EXPECT_NEAR(c.f_hz, wd / (2 * M_PI), 1e-4 * f);
  }
  ASSERT_GE(r.bands.size(), 2u);
  for (const AmplitudeBand& b : r.bands) EXPECT_NEAR(b.zeta, zeta, 1e-3 * zeta);
}

TEST(LogDecrement, AmplitudeDependentDampingShowsInBands) {
  // Quadratic (air-drag-like) damping: the decrement grows with the amplitude. Envelope
  // dA/dt = -s0 A - c A^2 integrated exactly: A(t) = s0 / ((s0/A0 + c) e^{s0 t} - c).
  Signal s;
  const double fs = 1000, f = 5.0, w = 2 * M_PI * f, s0 = 0.2, c = 2.0, A0 = 1.0;
  for (int i = 0; i < 20000; ++i) {
    const double t = i / fs, A = s0 / ((s0 / A0 + c) * std::exp(s0 * t) - c);
    s.t_s.push_back(t);
    s.frame.push_back(i);
    s.value.push_back(A * std::cos(w * t));
  }
  const SignalLayout L = analyse_layout(s);
  const DecrementResult r = log_decrement_from_peaks(find_half_cycle_peaks(s, L, s.value, f, 0.0), f, w);
  ASSERT_GE(r.bands.size(), 3u);
  // Local decay rate s0 + c A: the largest-amplitude band decays fastest.
  EXPECT_GT(r.bands.back().log_decrement, 1.5 * r.bands.front().log_decrement);
  const AmplitudeBand& top = r.bands.back();
  const double a_mid = std::sqrt(top.amplitude_min * top.amplitude_max);
  EXPECT_NEAR(top.log_decrement, (s0 + c * a_mid) / f, 0.15 * (s0 + c * a_mid) / f);
}

}  // namespace
}  // namespace flexid::identify
