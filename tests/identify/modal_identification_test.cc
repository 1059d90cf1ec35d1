// Modes from synthetic damped sinusoids: accuracy against the true values and the Cramér–Rao bound,
// coverage of the reported standard errors, gaps.
#include "flexid/identify/modal_identification.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "synthetic_signal.h"

namespace flexid::identify {
namespace {

using testing::TrueMode;

TEST(ModalIdentification, CleanOneModeIsExact) {
  // No noise: only round-off and the block averaging's model (exact) remain.
  const std::vector<TrueMode> modes = {{4.315, 0.002, 0.01, 0.3}};
  const Signal s = testing::make_signal(modes, 500.0, 10000, INFINITY, 1, 0.123);
  Identifier id;
  const Identification r = id.identify(s);
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_NEAR(r.modes[0].fit.f_hz, 4.315, 1e-9);
  EXPECT_NEAR(r.modes[0].fit.zeta, 0.002, 1e-9);
  EXPECT_NEAR(r.modes[0].fit.amplitude, 0.01, 1e-9);
  EXPECT_NEAR(r.fit.offset, 0.123, 1e-9);
  // The spectrum's sub-bin start: far below the bin (0.0125 Hz here, zero-padded 0.0061 Hz).
  EXPECT_LT(std::abs(r.modes[0].spectral_f_hz - 4.315), 0.05 * r.spectrum_bin_hz * 2);
  // Peak decrement on a clean trace: sub-sample parabola heights, bias far below 0.1 %.
  ASSERT_TRUE(r.modes[0].has_decrement);
  const double delta = 2 * M_PI * 0.002 / std::sqrt(1 - 0.002 * 0.002);
  EXPECT_NEAR(r.modes[0].decrement.log_decrement, delta, 1e-3 * delta);
  EXPECT_NEAR(r.modes[0].decrement.zeta, 0.002, 2e-6);
  EXPECT_GT(r.modes[0].decrement.peaks, 150);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(ModalIdentification, TwoModesCleanAndSorted) {
  const std::vector<TrueMode> modes = {{27.3, 0.004, 0.002, 1.0}, {4.315, 0.002, 0.01, 0.3}};
  const Signal s = testing::make_signal(modes, 1000.0, 20000, INFINITY, 1);
  Identifier id;
  const Identification r = id.identify(s);
  ASSERT_EQ(r.modes.size(), 2u);
  EXPECT_NEAR(r.modes[0].fit.f_hz, 4.315, 1e-8);
  EXPECT_NEAR(r.modes[1].fit.f_hz, 27.3, 1e-8);
  EXPECT_NEAR(r.modes[0].fit.zeta, 0.002, 1e-8);
  EXPECT_NEAR(r.modes[1].fit.zeta, 0.004, 1e-8);
  // Band-limited decrement of mode 2 (the others subtracted): within 0.5 %.
  ASSERT_TRUE(r.modes[1].has_decrement);
  EXPECT_NEAR(r.modes[1].decrement.zeta, 0.004, 0.005 * 0.004);
}

struct Stats {
  double rms_f = 0, rms_zeta = 0;
  int covered_f = 0, covered_zeta = 0, n = 0;
};

Stats trials(const std::vector<TrueMode>& modes, double fs, size_t n, double snr_db, int count, unsigned seed0,
             size_t mode_index, std::pair<double, double>* crb) {
  Stats st;
  Identifier id;
  for (int t = 0; t < count; ++t) {
    double sd = 0;
    const Signal s = testing::make_signal(modes, fs, n, snr_db, seed0 + static_cast<unsigned>(t), 0.05, &sd);
    if (t == 0) *crb = testing::cramer_rao(modes, s, sd)[mode_index];
    const Identification r = id.identify(s);
    // modes[] of the input may be unsorted; match by frequency.
    const TrueMode& m = modes[mode_index];
    const ModeReport* best = nullptr;
    for (const ModeReport& x : r.modes)
      if (!best || std::abs(x.fit.f_hz - m.f_hz) < std::abs(best->fit.f_hz - m.f_hz)) best = &x;
    EXPECT_NE(best, nullptr);
    if (!best) continue;
    const double ef = best->fit.f_hz - m.f_hz, ez = best->fit.zeta - m.zeta;
    st.rms_f += ef * ef;
    st.rms_zeta += ez * ez;
    st.covered_f += std::abs(ef) <= 1.96 * best->fit.f_std_hz;
    st.covered_zeta += std::abs(ez) <= 1.96 * best->fit.zeta_std;
    ++st.n;
  }
  st.rms_f = std::sqrt(st.rms_f / st.n);
  st.rms_zeta = std::sqrt(st.rms_zeta / st.n);
  return st;
}

TEST(ModalIdentification, FrequencyErrorWithinTwiceCramerRao) {
  // The paper's beam: 4.315 Hz, zeta 0.002, 500 fps for 10 s. RMS error over seeded trials against the
  // bound's standard deviation: an efficient estimator gives ~1; 2 leaves room for the RMS of few
  // trials (chi with 30 dof: 1.3 at the 99.9 % point) and the block averaging's ~1 % information loss.
  const std::vector<TrueMode> modes = {{4.315, 0.002, 0.01, 0.3}};
  const int n = testing::sanitized() ? 8 : 30;
  for (double snr : {40.0, 30.0, 20.0}) {
    std::pair<double, double> crb;
    const Stats st = trials(modes, 500.0, 5000, snr, n, 100 + static_cast<unsigned>(snr) * 1000, 0, &crb);
    std::printf("SNR %4.0f dB: rms f error %.3e Hz (CRB %.3e, ratio %.2f), rms zeta error %.3e (CRB %.3e, ratio %.2f)\n",
                snr, st.rms_f, crb.first, st.rms_f / crb.first, st.rms_zeta, crb.second, st.rms_zeta / crb.second);
    EXPECT_LT(st.rms_f, 2.0 * crb.first) << snr << " dB";
    EXPECT_LT(st.rms_zeta, 2.0 * crb.second) << snr << " dB";
  }
  // 10 dB: still found and near the bound (the bound is asymptotic; 3x allowed here).
  std::pair<double, double> crb;
  const Stats st = trials(modes, 500.0, 5000, 10.0, n, 200, 0, &crb);
  std::printf("SNR   10 dB: rms f error %.3e Hz (CRB %.3e, ratio %.2f)\n", st.rms_f, crb.first, st.rms_f / crb.first);
  EXPECT_LT(st.rms_f, 3.0 * crb.first);
}

TEST(ModalIdentification, ZetaWithinTwoPercentAt40dB) {
  // Every trial at 40 dB: the fit and the peak regression within 2 % of the true zeta (here the CRB
  // is ~0.4 % of zeta, so 2 % is ~5 sigma for the fit; the peak method is less efficient).
  const std::vector<TrueMode> modes = {{4.315, 0.002, 0.01, 0.3}};
  Identifier id;
  const int n = testing::sanitized() ? 3 : 20;
  for (int t = 0; t < n; ++t) {
    const Signal s = testing::make_signal(modes, 500.0, 10000, 40.0, 300 + static_cast<unsigned>(t));
    const Identification r = id.identify(s);
    ASSERT_EQ(r.modes.size(), 1u);
    EXPECT_NEAR(r.modes[0].fit.zeta, 0.002, 0.02 * 0.002) << "trial " << t;
    ASSERT_TRUE(r.modes[0].has_decrement);
    EXPECT_NEAR(r.modes[0].decrement.zeta, 0.002, 0.02 * 0.002) << "trial " << t;
  }
}

TEST(ModalIdentification, StandardErrorsCover95Percent) {
  // Two modes (an impact-test-like trace) at 20 dB, 200 seeded trials: the share of trials whose
  // true error lies within 1.96 reported standard errors. Binomial(200, 0.95): sd 1.5 %, so
  // [90 %, 99 %] is a > 3 sigma band; under the sanitizers 40 trials and [80 %, 100 %].
  const std::vector<TrueMode> modes = {{4.315, 0.002, 0.01, 0.3}, {27.3, 0.005, 0.004, 1.1}};
  const bool san = testing::sanitized();
  const int n = san ? 40 : 200;
  const double lo = san ? 0.80 : 0.90, hi = san ? 1.0 : 0.99;
  for (size_t k = 0; k < 2; ++k) {
    std::pair<double, double> crb;
    const Stats st = trials(modes, 500.0, 4000, 20.0, n, 1000, k, &crb);
    const double cf = static_cast<double>(st.covered_f) / st.n, cz = static_cast<double>(st.covered_zeta) / st.n;
    std::printf("mode %zu: coverage f %.3f zeta %.3f over %d trials; rms f error / CRB %.2f, zeta %.2f\n", k + 1, cf,
                cz, st.n, st.rms_f / crb.first, st.rms_zeta / crb.second);
    EXPECT_GE(cf, lo);
    EXPECT_LE(cf, hi);
    EXPECT_GE(cz, lo);
    EXPECT_LE(cz, hi);
  }
}

TEST(ModalIdentification, LongerBlocksAfterAModeDecayedKeepItsBound) {
  // 40 s at 500 fps: mode 2 (27.3 Hz, zeta 0.005) is below the noise after ~10 s, so the fit
  // switches to blocks sized for mode 1 there (fewer than half the blocks). Mode 2's RMS errors
  // stay within 1.5x its Cramér–Rao bound (30 trials; the information given up is < 0.1 %).
  const std::vector<TrueMode> modes = {{4.315, 0.002, 0.01, 0.3}, {27.3, 0.005, 0.004, 1.1}};
  const int n = testing::sanitized() ? 10 : 30;
  std::pair<double, double> crb;
  const Stats st = trials(modes, 500.0, 20000, 30.0, n, 5000, 1, &crb);
  std::printf("adaptive blocks, mode 2: rms f error / CRB %.2f, zeta %.2f, coverage f %.2f zeta %.2f\n",
              st.rms_f / crb.first, st.rms_zeta / crb.second, double(st.covered_f) / st.n, double(st.covered_zeta) / st.n);
  EXPECT_LT(st.rms_f, 1.5 * crb.first);
  EXPECT_LT(st.rms_zeta, 1.5 * crb.second);
  Identifier id;
  const Identification r = id.identify(testing::make_signal(modes, 500.0, 20000, 30.0, 5000));
  EXPECT_LT(r.fit.blocks, 20000 / r.fit.block_length / 2);
}

TEST(ModalIdentification, GapsAreNotFilledAndDoNotBias) {
  // Remove 5 runs of 200 frames (and every 97th frame): the fit uses the remaining samples at their
  // times; on a clean trace the result stays exact, and the report says what was done.
  const std::vector<TrueMode> modes = {{4.315, 0.002, 0.01, 0.3}};
  const Signal full = testing::make_signal(modes, 500.0, 10000, INFINITY, 1);
  Signal s;
  for (size_t i = 0; i < full.value.size(); ++i) {
    const bool gap = (i % 2000) >= 1000 && (i % 2000) < 1200;
    if (gap || i % 97 == 50) continue;
    s.t_s.push_back(full.t_s[i]);
    s.value.push_back(full.value[i]);
    s.frame.push_back(full.frame[i]);
  }
  Identifier id;
  const Identification r = id.identify(s);
  EXPECT_GT(r.gaps.segments, 10);
  EXPECT_EQ(r.gaps.missing_frames, static_cast<long>(full.value.size() - s.value.size()));
  EXPECT_NE(r.gaps.method.find("nothing filled"), std::string::npos);
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_NEAR(r.modes[0].fit.f_hz, 4.315, 1e-9);
  EXPECT_NEAR(r.modes[0].fit.zeta, 0.002, 1e-9);
  ASSERT_TRUE(r.modes[0].has_decrement);
  EXPECT_NEAR(r.modes[0].decrement.zeta, 0.002, 0.01 * 0.002);
}

TEST(ModalIdentification, RejectsSignalsWithoutAnOscillation) {
  Identifier id;
  // Too few samples.
  Signal s = testing::make_signal({{4.0, 0.0, 1.0, 0.0}}, 100.0, 10, INFINITY, 1);
  EXPECT_THROW(id.identify(s), std::invalid_argument);
  // Half a cycle only.
  s = testing::make_signal({{4.0, 0.0, 1.0, 0.0}}, 1000.0, 120, INFINITY, 1);
  EXPECT_THROW(id.identify(s), std::invalid_argument);
  // A NaN.
  s = testing::make_signal({{4.0, 0.0, 1.0, 0.0}}, 100.0, 1000, INFINITY, 1);
  s.value[10] = NAN;
  EXPECT_THROW(id.identify(s), std::invalid_argument);
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

TEST(ModalIdentification, WarnsAboutLargeAmplitudesAndHarmonics) {
  // A 0.4 m beam swinging 50 mm (12.5 % of its length, above the 5 % threshold), with a small
  // component at exactly 2 f1 (what a nonlinear oscillation adds): both warned about.
  const std::vector<testing::TrueMode> modes = {{1.2, 0.01, 0.05, 0.0}, {2.4, 0.01, 0.002, 0.0}};
  const Signal s = testing::make_signal(modes, 200.0, 4000, 40.0, 5);
  IdentifyOptions o;
  o.reference_length_m = 0.4;
  Identifier id(o);
  const Identification r = id.identify(s);
  bool large = false, harmonic = false;
  for (const Warning& w : r.warnings) {
    large = large || (w.code == "large_amplitude" && w.concerns == "modes[0]");
    harmonic = harmonic || (w.code == "harmonic" && w.concerns == "modes[1]" && w.text.find("2 x f1") != std::string::npos);
  }
  EXPECT_TRUE(large);
  EXPECT_TRUE(harmonic);
  ASSERT_EQ(r.modes.size(), 2u);
  EXPECT_FALSE(r.modes[0].possible_harmonic);
  EXPECT_TRUE(r.modes[1].possible_harmonic);
  EXPECT_EQ(r.modes[1].harmonic_order, 2);
  EXPECT_TRUE(trusted(r.warnings));
  // The same trace on a 2 m beam (2.5 %): no large-amplitude warning.
  o.reference_length_m = 2.0;
  Identifier id2(o);
  for (const Warning& w : id2.identify(s).warnings) EXPECT_NE(w.code, "large_amplitude") << w.text;
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

TEST(DampedSinusoids, TinySolverAndCeresProblemAgree) {
  // The two Levenberg–Marquardt implementations reach the same least-squares minimum: f and zeta
  // agree to 1e-3 of their standard errors on a noisy two-mode trace.
  const std::vector<testing::TrueMode> modes = {{4.315, 0.002, 0.01, 0.3}, {27.3, 0.005, 0.004, 1.1}};
  const Signal s = testing::make_signal(modes, 500.0, 4000, 20.0, 77);
  const SignalLayout L = analyse_layout(s);
  DampedSinusoidOptions a, b;
  b.solver = DampedSinusoidOptions::Solver::kCeresProblem;
  const std::vector<DampedSinusoidStart> start = {{4.31, -1.0}, {27.32, -1.0}};
  const DampedSinusoidFit fa = fit_damped_sinusoids(s, L, start, a), fb = fit_damped_sinusoids(s, L, start, b);
  ASSERT_EQ(fa.modes.size(), 2u);
  ASSERT_EQ(fb.modes.size(), 2u);
  EXPECT_TRUE(fa.converged);
  EXPECT_TRUE(fb.converged);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(fa.modes[k].f_hz, fb.modes[k].f_hz, 1e-3 * fa.modes[k].f_std_hz);
    EXPECT_NEAR(fa.modes[k].zeta, fb.modes[k].zeta, 1e-3 * fa.modes[k].zeta_std);
    EXPECT_NEAR(fa.modes[k].zeta_std, fb.modes[k].zeta_std, 1e-3 * fa.modes[k].zeta_std);
  }
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

// A free decay whose damping grows with amplitude, zeta(A) = 0.002 + 0.004 A / A0 (dry friction in a
// clamp, air drag): the envelope integrated exactly step by step, dA/dt = -zeta(A) omega A, at 500 Hz
// for 10 s of a 4 Hz mode, 0.1 % noise. The sliding-window decrements follow zeta(A) at each
// window's amplitude (within 15 %: a 4-cycle window averages over a 2 % spread of amplitude plus the
// noise), the bands differ by far more than their errors, and the warning concerns mode 1.
Signal amplitude_dependent_decay(double fs, double seconds, unsigned seed) {
  const double w = 2 * M_PI * 4.0, a0 = 0.01;
  Signal s;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-5);
  double a = a0;
  const int fine = 20;  // envelope substeps per sample
  for (size_t i = 0; i < static_cast<size_t>(fs * seconds); ++i) {
    const double t = static_cast<double>(i) / fs;
    s.t_s.push_back(t);
    s.frame.push_back(static_cast<long>(i));
    s.value.push_back(a * std::cos(w * t) + noise(rng));
    for (int k = 0; k < fine; ++k) a *= std::exp(-(0.002 + 0.004 * a / a0) * w / (fs * fine));
  }
  return s;
}

TEST(ModalIdentification, AmplitudeDependentDampingIsShownAndWarned) {
  Identifier id;
  const Identification r = id.identify(amplitude_dependent_decay(500.0, 10.0, 7));
  ASSERT_FALSE(r.modes.empty());
  const ModeReport& m = r.modes.front();
  ASSERT_TRUE(m.has_decrement);
  ASSERT_GT(m.decrement.windows.size(), 10u);
  for (const DecrementWindow& win : m.decrement.windows) {
    const double truth = 0.002 + 0.004 * win.amplitude / 0.01;
    EXPECT_NEAR(win.zeta, truth, 0.15 * truth) << "at amplitude " << win.amplitude;
  }
  bool warned = false;
  for (const Warning& w : r.warnings)
    warned |= w.code == "amplitude_dependent_damping" && w.concerns == "modes[0]" && w.severity == Severity::kWarning;
  EXPECT_TRUE(warned);
}

// The same mode with one damping ratio: the windows scatter about it within their errors and no
// warning is given. At 16 samples per second (4 per period) the parabola through the samples near a
// peak cannot give its height: no decrement (and no false trend with amplitude), said in a warning.
TEST(ModalIdentification, ConstantDampingGivesNoAmplitudeWarningAndFewSamplesNoDecrement) {
  const Signal s = testing::make_signal({{4.0, 0.004, 0.01, 0.3}}, 500.0, 5000, 60.0, 11);
  Identifier id;
  const Identification r = id.identify(s);
  ASSERT_TRUE(r.modes.front().has_decrement);
  for (const DecrementWindow& win : r.modes.front().decrement.windows)
    EXPECT_NEAR(win.zeta, 0.004, 4 * win.zeta_std + 1e-4);
  for (const Warning& w : r.warnings) EXPECT_NE(w.code, "amplitude_dependent_damping") << w.text;
  const Signal coarse = testing::make_signal({{4.0, 0.004, 0.01, 0.3}}, 16.0, 160, 60.0, 11);
  Identifier id2;
  const Identification rc = id2.identify(coarse);
  ASSERT_FALSE(rc.modes.empty());
  EXPECT_FALSE(rc.modes.front().has_decrement);
  bool said = false;
  for (const Warning& w : rc.warnings) {
    EXPECT_NE(w.code, "amplitude_dependent_damping") << w.text;
    said |= w.code == "no_peak_decrement" && w.text.find("samples per period") != std::string::npos;
  }
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace flexid::identify
