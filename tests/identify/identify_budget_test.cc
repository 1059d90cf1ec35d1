// identify's uncertainty budget: the robust standard errors against the scatter of repeated fits
// under correlated noise, the frame rate's premise (times scale, ratios do not), the amplitude
// shift against the backbone's quadratic law and against a finer model's linear frequency, and a
// large release whose harmonic starts run to the fundamental.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "flexid/ancf/simulate.h"
#include "flexid/identify/amplitude_shift.h"
#include "flexid/identify/ancf_modulus.h"
#include "flexid/identify/modal_identification.h"
#include "flexid/identify/mode_budget.h"
#include "synthetic_signal.h"

namespace flexid::identify {
namespace {

using testing::TrueMode;

/// The mode's signal plus stationary AR(1) noise e_i = rho e_{i-1} + w_i of standard deviation sd.
Signal ar1_signal(const TrueMode& mode, double fs, size_t n, double rho, double sd, unsigned seed) {
  Signal s = testing::make_signal({mode}, fs, n, INFINITY, seed);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  double e = sd * g(rng);
  for (double& v : s.value) {
    v += e;
    e = rho * e + sd * std::sqrt(1 - rho * rho) * g(rng);
  }
  return s;
}

/// A horizontal 0.4 m steel rod of 1 mm diameter with a 20 g tip body: it sags by about a third of
/// its length, so its free decays are strongly nonlinear at the release's amplitude.
ancf::BeamExperiment sagging_rod(int elements, ancf::InitialShape shape, double tip_force_n) {
  ancf::BeamExperiment ex;
  ancf::CantileverSpec& s = ex.structure;
  s.length_m = 0.4;
  s.section = ancf::CrossSection::circle(1e-3);
  s.density_kg_m3 = 7850;
  s.youngs_modulus_pa = 2e11;
  s.elements = elements;
  s.tip_body = ancf::TipBodySpec{0.02, Eigen::Vector2d::Zero(), 0.0};
  ex.initial.shape = shape;
  ex.initial.tip_force_n = Eigen::Vector2d(0.0, tip_force_n);
  ex.simulation.duration_s = 6.0;
  return ex;
}

/// y of the marker at fs from a simulated path (linear between the 1 ms outputs).
Signal sampled_y(const ancf::MarkerPath<double, 2>& path, double fs, double duration_s) {
  Signal s;
  const double h = path.t_s[1] - path.t_s[0];
  for (long k = 0; static_cast<double>(k) / fs <= duration_s; ++k) {
    const double t = static_cast<double>(k) / fs;
    const size_t j = std::min(static_cast<size_t>(t / h), path.size() - 2);
    const double w = (t - path.t_s[j]) / h;
    s.t_s.push_back(t);
    s.value.push_back((1 - w) * path.position_m[j].y() + w * path.position_m[j + 1].y());
    s.frame.push_back(k);
  }
  return s;
}

TEST(IdentifyBudget, RobustStandardErrorMatchesTheScatterUnderCorrelatedNoise) {
  // One mode, 4000 samples at 500 fps, AR(1) noise rho 0.95 (correlated over ~20 samples, three
  // blocks of the fit): the white-noise standard error misses the scatter by a factor ~2.5 (the
  // test checks it does, so that it can fail), the Newey-West one should match it. Bound [0.6, 1.4]:
  // the scatter of 60 fits is itself uncertain by ~9 % (1/sqrt(2 n)), and the Bartlett kernel is
  // biased low by ~10-20 % under this correlation unless prewhitened (robust_covariance.h). Sanitizers:
  // 15 fits, [0.4, 1.8]. zeta's the same way. Measured (Release): f robust 0.98, white 0.59; zeta
  // robust 0.99.
  const TrueMode mode{4.3, 0.01, 1.0, 0.4};
  const bool san = testing::sanitized();
  const int n = san ? 15 : 60;
  std::vector<double> f, zeta;
  double robust = 0, white = 0, zeta_robust = 0;
  Identifier id;
  for (int i = 0; i < n; ++i) {
    const Identification r = id.identify(ar1_signal(mode, 500.0, 4000, 0.95, 0.05, 100 + static_cast<unsigned>(i)));
    ASSERT_FALSE(r.modes.empty());
    // The mode (red noise may add a low-frequency peak of its own).
    const FittedMode* m = &r.modes.front().fit;
    for (const ModeReport& k : r.modes)
      if (std::abs(k.fit.f_hz - mode.f_hz) < std::abs(m->f_hz - mode.f_hz)) m = &k.fit;
    f.push_back(m->f_hz);
    zeta.push_back(m->zeta);
    zeta_robust += m->zeta_std_robust / n;
    robust += m->f_std_robust_hz / n;
    white += m->f_std_hz / n;
  }
  const auto stdev = [n](const std::vector<double>& v) {
    double mean = 0, var = 0;
    for (double x : v) mean += x / n;
    for (double x : v) var += (x - mean) * (x - mean) / (n - 1);
    return std::sqrt(var);
  };
  const double scatter = stdev(f), zeta_scatter = stdev(zeta);
  std::printf("f scatter %.3g Hz; mean robust std %.3g (ratio %.2f), white %.3g (ratio %.2f); zeta ratio %.2f\n",
              scatter, robust, robust / scatter, white, white / scatter, zeta_robust / zeta_scatter);
  EXPECT_GT(zeta_robust / zeta_scatter, san ? 0.4 : 0.6);
  EXPECT_LT(zeta_robust / zeta_scatter, san ? 1.8 : 1.4);
  EXPECT_GT(robust / scatter, san ? 0.4 : 0.6);
  EXPECT_LT(robust / scatter, san ? 1.8 : 1.4);
  // The white-noise error misses the scatter (bound 0.6; 0.8 under the sanitizers, whose 15 fits
  // leave the scatter uncertain by ~18 %), and the robust one is well above it whatever the scatter.
  EXPECT_LT(white / scatter, san ? 0.8 : 0.6);
  EXPECT_GT(robust / white, 1.3);
}

TEST(IdentifyBudget, FrameRateScalesTheFrequencyAndNotTheDampingRatio) {
  // The premise of the frame-rate component: the same frames on a clock 1e-3 faster give f
  // (1 + 1e-3) and the same zeta (to the fit's tolerance, 1e-9 relative).
  const TrueMode mode{4.3, 0.01, 1.0, 0.4};
  Signal s = testing::make_signal({mode}, 500.0, 4000, 40.0, 7);
  Identifier id;
  const FittedMode a = id.identify(s).modes.front().fit;
  for (double& t : s.t_s) t /= 1.001;
  const FittedMode b = id.identify(s).modes.front().fit;
  EXPECT_NEAR(b.f_hz / a.f_hz, 1.001, 1e-9);
  EXPECT_NEAR(b.zeta / a.zeta, 1.0, 1e-8);
  SpecTolerances tol;
  tol.frame_rate = 2e-4;
  const UncertaintyBudget u = mode_budget(a, tol);
  const UncertaintyComponent* fr = u.find("frame_rate");
  ASSERT_NE(fr, nullptr);
  EXPECT_NEAR(fr->std[0], 2e-4 * a.f_hz, 1e-15);
  EXPECT_EQ(fr->std[1], 0.0);
  EXPECT_FALSE(fr->defaulted);
}

TEST(IdentifyBudget, AmplitudeShiftGrowsWithTheSquareOfTheAmplitude) {
  // A backbone curve is even in the amplitude: at small amplitudes the shift of the frequency is
  // c A^2. Releases from a tip force F and 2 F (amplitudes ~20 and ~46 mm, 5 and 11 % of the
  // length) must give shifts in the ratio (A2 / A1)^2 within 15 % (the next, quartic, term: ~6 %
  // here). The shifts (3e-4 and 2e-3 Hz) stand well above the ~1e-5 Hz to which a simulated decay
  // that is not exactly a damped sinusoid fixes its frequency (below ~5 mm that floor dominates).
  FittedMode measured;
  measured.sigma_per_s = 0.05;
  double shift[2], amplitude[2];
  for (int k = 0; k < 2; ++k) {
    const ancf::BeamExperiment ex = sagging_rod(8, ancf::InitialShape::kStaticTipForce, 0.04 * (k + 1));
    measured.amplitude = 0.0;  // no rescaling: the model's own amplitude
    const AmplitudeShift a = amplitude_shift(ex, 2e11, measured, 6.0, 100.0, 1);
    shift[k] = a.f_shift_hz;
    amplitude[k] = a.simulated_amplitude;
    std::printf("F %.3f N: amplitude %.4g m, f shift %.4g Hz of %.5f Hz\n", 0.04 * (k + 1), a.simulated_amplitude,
                a.f_shift_hz, a.linear_f_hz);
  }
  const double expected = std::pow(amplitude[1] / amplitude[0], 2);
  EXPECT_NEAR(shift[1] / shift[0], expected, 0.15 * expected);
  EXPECT_GT(std::abs(shift[0]), 1e-4);  // measurable: not a zero compared with a zero
}

TEST(IdentifyBudget, AmplitudeShiftBringsALargeReleaseNearTheLinearFrequency) {
  // Truth: the rod on 16 elements released straight (its tip swings by ~40 % of the length), y at
  // 100 fps. Its linear f1 is the 16-element model's eigenproblem about the sag. The frequency of
  // the decay lies ~3 % below; the shift, computed on the 8-element model at the E that f implies,
  // must explain at least 60 % of that gap (the budget needs |shift| >~ |error| / 2 for 2 sigma).
  if (testing::sanitized()) GTEST_SKIP() << "two 6 s simulations and an E solve: Release only";
  ancf::BeamExperiment truth = sagging_rod(16, ancf::InitialShape::kStraight, 0.0);
  truth.structure.damping = {0.1, 0.0};
  const Signal y = sampled_y(ancf::simulate_marker(truth), 100.0, 6.0);
  const FittedMode measured = Identifier().identify(y).modes.front().fit;
  const double f_linear = ancf_first_frequency<ancf::CantileverModel>(truth.structure, 2e11).f1_hz;
  const ancf::BeamExperiment nominal = sagging_rod(8, ancf::InitialShape::kStraight, 0.0);
  const double E0 = ancf_youngs_modulus<ancf::CantileverModel>(nominal.structure, measured.f_hz).youngs_modulus_pa;
  const AmplitudeShift a = amplitude_shift(nominal, E0, measured, 6.0, 100.0, 1);
  const double gap = measured.f_hz - f_linear;
  std::printf("decay %.5f Hz, linear %.5f Hz (gap %.4g); shift %.4g (E %.4g Pa); left %.4g\n", measured.f_hz, f_linear,
              gap, a.f_shift_hz, E0, gap - a.f_shift_hz);
  EXPECT_LT(gap, -0.01 * f_linear);  // the decay is far from linear
  EXPECT_LT(std::abs(gap - a.f_shift_hz), 0.4 * std::abs(gap));
}

TEST(IdentifyBudget, HarmonicStartsThatRunToTheFundamentalAreDropped) {
  // A noise-free large release: its frequency drifts with the amplitude, and the joint fit once
  // pulled the starts at 2 f1 and 3 f1 onto the fundamental, so that no mode passed and identify
  // failed. Reference for f1: the mean period from the signal's zero crossings (interpolated) over
  // the record, within 1 % (the frequency drifts by ~1 % over the record, and the fit weights the
  // early, larger cycles more than the crossings do); and no second mode within 5 % of it.
  ancf::BeamExperiment ex = sagging_rod(8, ancf::InitialShape::kStraight, 0.0);
  ex.structure.damping = {0.27, 0.0};
  const Signal y = sampled_y(ancf::simulate_marker(ex), 100.0, 6.0);
  const Identification r = Identifier().identify(y);
  double mean = 0;
  for (double v : y.value) mean += v / static_cast<double>(y.value.size());
  std::vector<double> up;  // upward crossings of the mean
  for (size_t i = 1; i < y.value.size(); ++i)
    if (y.value[i - 1] < mean && y.value[i] >= mean)
      up.push_back(y.t_s[i - 1] + (mean - y.value[i - 1]) / (y.value[i] - y.value[i - 1]) * (y.t_s[i] - y.t_s[i - 1]));
  ASSERT_GE(up.size(), 3u);
  const double f_crossings = static_cast<double>(up.size() - 1) / (up.back() - up.front());
  std::printf("f1 %.5f Hz, zero crossings %.5f Hz, %zu modes\n", r.modes.front().fit.f_damped_hz, f_crossings,
              r.modes.size());
  EXPECT_NEAR(r.modes.front().fit.f_damped_hz, f_crossings, 0.01 * f_crossings);
  for (size_t k = 1; k < r.modes.size(); ++k) EXPECT_GT(r.modes[k].fit.f_hz, 1.05 * r.modes.front().fit.f_hz);
}

}  // namespace
}  // namespace flexid::identify
