// The Ceres fit against truth that is not the fit: synthetic tracks simulated with known E and
// alpha (ancf, double, on the step grid) plus seeded noise; a gravity-aware linear E from ancf's
// modal analysis solved for E here; derivatives against central differences of double simulations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "fit_test_util.h"
#include "flexid/ancf/modal.h"
#include "flexid/ancf/statics.h"
#include "flexid/identify/fit.h"

namespace flexid::identify {
namespace {

using testing::paper_case;
using testing::sanitized;
using testing::synthetic_track;

// d r / d u from one Jet simulation against central differences of double simulations, for every
// optional unknown at once (8 unknowns: the Jet<4> path). Steps are relative 1e-4 (E, tip mass) or
// absolute (alpha 1e-4 /s, beta 1e-6 s, t0 1e-5 s, rotation 1e-5, offsets 1e-5 m); the truncation
// error is O(step^2) and the Newton tolerance (set to 1e-11 of the beam length here: the default
// 1e-8 would put ~4e-9 m of solver noise into differences of the smallest steps) adds <= 1e-6
// relative, so columns must agree to 1e-4 of their norm.
TEST(FitDerivatives, JacobianMatchesCentralDifferencesOfDoubleSimulations) {
  ancf::BeamExperiment ex = paper_case(4);
  ex.simulation.integrator.tolerance = 1e-11;
  const double duration = sanitized() ? 0.3 : 1.0;
  const MeasuredPath track = synthetic_track(ex, 250, duration, 0.0, 1e-4, 7);
  FitOptions o;
  o.fit_beta = o.fit_time_shift = o.fit_calibration = o.fit_tip_mass = true;
  const std::vector<std::string> names = fit_unknown_names(o);
  ASSERT_EQ(names.size(), 8u);
  Eigen::VectorXd u(8);
  u << 2.1e11, 0.03, 2e-5, 0.013, 0.01, 1e-3, -2e-3, 0.021;
  const std::vector<double> step = {2.1e11 * 1e-4, 1e-4, 1e-6, 1e-5, 1e-5, 1e-5, 1e-5, 0.021 * 1e-4};
  Eigen::VectorXd r;
  const Eigen::MatrixXd J = testing::checked_fit_jacobian(ex, track, o, u, step, 1e-4, &r);
  ASSERT_EQ(J.rows(), 2 * static_cast<int>(track.size()));
  // The gradient of the cost, J^T r, against the same differences.
  Eigen::VectorXd g = J.transpose() * r;
  for (int j = 0; j < 8; ++j) {
    Eigen::VectorXd up = u, um = u, rp, rm;
    up[j] += step[j];
    um[j] -= step[j];
    fit_residuals(ex, track, o, up, &rp, nullptr);
    fit_residuals(ex, track, o, um, &rm, nullptr);
    const double fd = (0.5 * rp.squaredNorm() - 0.5 * rm.squaredNorm()) / (2 * step[j]);
    EXPECT_NEAR(g[j], fd, 1e-4 * std::abs(fd) + 1e-9 * J.col(j).norm() * r.norm()) << names[j];
  }
}

// The residuals themselves, at a time shift on the step grid, against the simulated marker minus
// the measured one computed here.
TEST(FitDerivatives, ResidualsAreSimulatedMinusMeasured) {
  ancf::BeamExperiment ex = paper_case(4, 0.5);
  const MeasuredPath track = synthetic_track(ex, 250, 0.4, 0.0, 1e-4, 3);
  FitOptions o;
  o.fit_time_shift = true;
  Eigen::VectorXd u(3), r;
  u << 2e11, 0.02, 0.012;  // 12 ms: on the 1 ms grid
  fit_residuals(ex, track, o, u, &r);
  const MeasuredPath exact = synthetic_track(ex, 250, 0.4, 0.012, 0.0, 0);
  for (size_t k = 0; k < track.size(); ++k) {
    EXPECT_NEAR(r[2 * k], exact.x_m[k] - track.x_m[k], 1e-10);
    EXPECT_NEAR(r[2 * k + 1], exact.y_m[k] - track.y_m[k], 1e-10);
  }
}

// Check 1: the paper's case (20 g, released straight, 6 s at 250 fps, 8 elements), noise
// 0.1 mm, start 20 % high in E and alpha = 0: E within 0.3 %, alpha within 5 %. The truth is
// simulated at half the fit's step (0.5 ms), so the fit does not see its own discretisation.
TEST(FitRecovery, PaperCaseFromTwentyPercentOff) {
  if (sanitized()) GTEST_SKIP() << "the whole 6 s fit is for the Release build";
  ancf::BeamExperiment truth = paper_case(8);
  truth.simulation.integrator.step_s = 0.5e-3;
  const MeasuredPath track = synthetic_track(truth, 250, 6.0, 0.0, 1e-4, 2026);
  ancf::BeamExperiment start = paper_case(8);
  start.structure.youngs_modulus_pa = 1.2 * 2e11;
  start.structure.damping.alpha_per_s = 0.0;
  const FitSummary s = fit(start, track);
  std::printf("%s\n", s.brief_report().c_str());
  EXPECT_TRUE(s.converged) << untrusted_reason(s.warnings);
  EXPECT_NEAR(s.youngs_modulus_pa, 2e11, 0.003 * 2e11);
  EXPECT_NEAR(s.alpha_per_s, 0.02, 0.05 * 0.02);
  EXPECT_LT(s.rms_residual_m, 2e-4);
  EXPECT_EQ(s.residuals, 2 * 1501);
}

// Without the period matching the least squares alone must still get there from 20 % off.
TEST(FitRecovery, LeastSquaresAloneFromTwentyPercentOffOnAShortTrack) {
  if (sanitized()) GTEST_SKIP() << "Release only";
  ancf::BeamExperiment truth = paper_case(4, 2.0);
  const MeasuredPath track = synthetic_track(truth, 250, 2.0, 0.0, 1e-4, 11);
  ancf::BeamExperiment start = truth;
  start.structure.youngs_modulus_pa = 1.2 * 2e11;
  start.structure.damping.alpha_per_s = 0.0;
  FitOptions o;
  o.estimate_youngs_modulus = o.estimate_alpha = false;
  const FitSummary s = fit(start, track, o);
  EXPECT_TRUE(s.converged) << s.brief_report();
  EXPECT_NEAR(s.youngs_modulus_pa, 2e11, 1e-4 * 2e11);  // same model as the truth: noise-limited
  EXPECT_NEAR(s.alpha_per_s, 0.02, 0.05 * 0.02);
}

// 20 % low (E = 1.6e11, alpha = 0): the soft beam whips round further. Should that start fail to
// simulate, the fit starts from a stiffer E and the period matching comes back down. 3 s of track,
// same model as the truth: E to 0.3 %, alpha to 5 %.
TEST(FitRecovery, TwentyPercentLowStart) {
  if (sanitized()) GTEST_SKIP() << "Release only";
  ancf::BeamExperiment truth = paper_case(8, 3.0);
  const MeasuredPath track = synthetic_track(truth, 250, 3.0, 0.0, 1e-4, 80);
  ancf::BeamExperiment start = truth;
  start.structure.youngs_modulus_pa = 0.8 * 2e11;
  start.structure.damping.alpha_per_s = 0.0;
  const FitSummary s = fit(start, track);
  std::printf("%s\n", s.brief_report().c_str());
  EXPECT_TRUE(s.converged) << untrusted_reason(s.warnings);
  EXPECT_NEAR(s.youngs_modulus_pa, 2e11, 0.003 * 2e11);
  EXPECT_NEAR(s.alpha_per_s, 0.02, 0.05 * 0.02);
  ASSERT_FALSE(s.estimate_log.empty());
}

// Check 2: the camera started 37 ms after the release; t0 found within one frame (4 ms).
TEST(FitRecovery, TimeShiftOf37msWithinOneFrame) {
  const bool light = sanitized();
  const double duration = light ? 0.6 : 3.0;
  ancf::BeamExperiment truth = paper_case(light ? 2 : 8);
  const MeasuredPath track = synthetic_track(truth, 250, duration, 0.037, 1e-4, 37);
  ancf::BeamExperiment start = truth;
  start.structure.youngs_modulus_pa = 1.1 * 2e11;
  start.structure.damping.alpha_per_s = 0.0;
  FitOptions o;
  o.fit_time_shift = true;
  const FitSummary s = fit(start, track, o);
  std::printf("%s\n", s.brief_report().c_str());
  EXPECT_NEAR(s.time_shift_s, 0.037, 1.0 / 250);
  EXPECT_NEAR(s.youngs_modulus_pa, 2e11, 0.003 * 2e11);
  ASSERT_NE(s.find("time_shift_s"), nullptr);
  EXPECT_GT(s.find("time_shift_s")->std, 0.0);
}

// Check 1 (second half): the reported standard deviations cover the true error in about
// 95 % of seeded trials. A cheaper configuration than the paper's (4 elements, 1.5 s at 250 fps,
// truth and fit on the same model so that only the noise separates them), noise 0.1 mm. With
// n = 40 trials the number inside +-1.96 std is Binomial(40, 0.95): >= 34 fails with probability
// ~1.4 %; inside +-1 std Binomial(40, 0.68): between 18 and 36. Both E and alpha.
TEST(FitCovariance, StandardDeviationsCoverTheTrueErrorIn95PercentOfTrials) {
  const int trials = sanitized() ? 3 : 40;
  ancf::BeamExperiment truth = paper_case(4, 1.5);
  const MeasuredPath clean = synthetic_track(truth, 250, 1.5, 0.0, 0.0, 0);
  ancf::BeamExperiment start = truth;
  start.structure.youngs_modulus_pa = 2e11 * 1.002;
  start.structure.damping.alpha_per_s = 0.015;
  FitOptions o;
  o.estimate_youngs_modulus = o.estimate_alpha = false;
  // The statistical part alone: the inputs exact, the same mesh as the truth.
  o.uncertainty.refine_mesh = o.uncertainty.refine_step = false;
  SpecTolerances& tol = o.uncertainty.tolerances;
  tol.length_m = tol.diameter_m = tol.density_kg_m3 = tol.tip_mass_kg = tol.tip_offset_m = tol.tip_inertia_kg_m2 = 0;
  tol.scale = tol.origin_m = tol.angle_rad = tol.frame_rate = 0;
  int e2 = 0, a2 = 0, e1 = 0, a1 = 0, conv = 0;
  std::mt19937_64 rng(95);
  std::normal_distribution<double> noise(0.0, 1e-4);
  for (int k = 0; k < trials; ++k) {
    MeasuredPath t = clean;
    for (size_t i = 0; i < t.size(); ++i) {
      t.x_m[i] += noise(rng);
      t.y_m[i] += noise(rng);
    }
    const FitSummary s = fit(start, t, o);
    conv += s.converged;
    const double ze = std::abs(s.youngs_modulus_pa - 2e11) / s.youngs_modulus_std_pa;
    const double za = std::abs(s.alpha_per_s - 0.02) / s.alpha_std_per_s;
    e2 += ze <= 1.96;
    a2 += za <= 1.96;
    e1 += ze <= 1.0;
    a1 += za <= 1.0;
  }
  std::printf("coverage over %d trials: E %d (1.96 std) %d (1 std), alpha %d %d\n", trials, e2, e1, a2, a1);
  EXPECT_EQ(conv, trials);
  if (trials < 40) return;
  EXPECT_GE(e2, 34);
  EXPECT_GE(a2, 34);
  EXPECT_GE(e1, 18);
  EXPECT_LE(e1, 36);
  EXPECT_GE(a1, 18);
  EXPECT_LE(a1, 36);
}

// Upward crossings of the mean, linearly interpolated: the mean period (written here, apart from
// the fit's own estimator).
double period_of(const std::vector<double>& t, const std::vector<double>& v) {
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  std::vector<double> up;
  for (size_t i = 1; i < v.size(); ++i)
    if (v[i - 1] < mean && v[i] >= mean) up.push_back(t[i - 1] + (t[i] - t[i - 1]) * (mean - v[i - 1]) / (v[i] - v[i - 1]));
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

// Check 3: a small-amplitude track (released from the gravity equilibrium under an extra
// 5 mN on the tip) agrees with the gravity-aware linear E: the E for which the first eigenfrequency
// of ancf's linearized_modes about the sagging equilibrium equals the track's frequency, found by
// bisection here. Within 0.5 % (the required tolerance; the amplitude's nonlinearity and the
// period estimate's resolution are both far below it).
TEST(FitRecovery, SmallAmplitudeAgreesWithGravityAwareLinearE) {
  if (sanitized()) GTEST_SKIP() << "Release only";
  ancf::BeamExperiment truth = paper_case(8, 4.0);
  truth.initial.shape = ancf::InitialShape::kStaticTipForce;
  truth.initial.tip_force_n = Eigen::Vector2d(0.0, -0.005);
  const MeasuredPath track = synthetic_track(truth, 250, 4.0, 0.0, 2e-5, 5);
  ancf::BeamExperiment start = truth;
  start.structure.youngs_modulus_pa = 2.2e11;
  start.structure.damping.alpha_per_s = 0.0;
  const FitSummary s = fit(start, track);
  EXPECT_TRUE(s.converged) << s.brief_report();

  const double f_track = 1.0 / period_of(track.t_s, track.y_m);
  const ancf::CantileverModel model(truth.structure);
  auto f1 = [&](double factor) {
    ancf::Parameters<double> p = model.nominal_parameters();
    p.stiffness_factor = factor;
    const Eigen::VectorXd q = ancf::solve_static<ancf::CantileverModel, double>(model, p, Eigen::Vector2d::Zero(),
                                                                                 model.reference_configuration());
    return ancf::linearized_modes(model, q, p, 1)[0].f_hz;
  };
  double lo = 0.5, hi = 2.0;
  ASSERT_LT(f1(lo), f_track);
  ASSERT_GT(f1(hi), f_track);
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f1(mid) < f_track ? lo : hi) = mid;
  }
  const double E_linear = 0.5 * (lo + hi) * truth.structure.youngs_modulus_pa;
  std::printf("small amplitude: f %.5f Hz, E linear %.5g Pa, E fit %.5g Pa\n", f_track, E_linear, s.youngs_modulus_pa);
  EXPECT_NEAR(s.youngs_modulus_pa, E_linear, 0.005 * E_linear);
}

// A track of 0.1 s (the first part of the fall): alpha is not determined (std ~ its value);
// converged false and a one-line warning naming it.
TEST(FitRankDeficiency, AlphaOnAVeryShortTrackIsFlagged) {
  ancf::BeamExperiment truth = paper_case(4, 0.3);
  const MeasuredPath track = synthetic_track(truth, 250, 0.1, 0.0, 1e-4, 1);
  FitOptions o;
  o.estimate_youngs_modulus = o.estimate_alpha = false;
  const FitSummary s = fit(truth, track, o);
  std::printf("%s\n", s.brief_report().c_str());
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(s.trusted());
  const std::string reason = untrusted_reason(s.warnings);
  EXPECT_NE(reason.find("alpha_per_s"), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos);
  bool names_alpha = false;
  for (const Warning& w : s.warnings) names_alpha |= w.severity == Severity::kUntrusted && w.concerns == "alpha_per_s";
  EXPECT_TRUE(names_alpha);
}

TEST(FitOptionsTest, Validate) {
  FitOptions o;
  EXPECT_NO_THROW(o.validate());
  o.max_iterations = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = FitOptions();
  o.step_tolerance_of_std = 1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = FitOptions();
  o.loss_scale_m = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = FitOptions();
  o.fit_time_shift = true;
  o.initial_time_shift_s = 1.0;
  o.max_time_shift_s = 0.5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(FitOptionsTest, TooFewSamplesAndNoTipBody) {
  ancf::BeamExperiment ex = paper_case(2, 0.1);
  MeasuredPath one;
  one.t_s = {0.0};
  one.x_m = {0.4};
  one.y_m = {0.0};
  EXPECT_THROW(fit(ex, one), std::invalid_argument);
  ex.structure.tip_body.reset();
  FitOptions o;
  o.fit_tip_mass = true;
  EXPECT_THROW(fit(ex, synthetic_track(ex, 250, 0.05, 0, 0, 0), o), std::invalid_argument);
}

}  // namespace
}  // namespace flexid::identify
