// The fit's uncertainty budget, each component against an independent reference: an input's
// sensitivity against central differences of whole refits (the input moved, the track fitted
// again), the discretisation against a refit on the refined mesh, the statistical part against the
// scatter of repeated fits over noise with a known autocorrelation.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fit_test_util.h"
#include "plate_test_util.h"
#include "flexid/identify/fit.h"

namespace flexid::identify {
namespace {

// No tolerance anywhere (each test gives the ones it checks), no mesh refinement.
FitOptions exact_inputs() {
  FitOptions o;
  SpecTolerances& t = o.uncertainty.tolerances;
  t.length_m = t.diameter_m = t.width_m = t.thickness_m = t.density_kg_m3 = t.tip_mass_kg = 0.0;
  t.tip_offset_m = t.tip_inertia_kg_m2 = t.scale = t.origin_m = t.angle_rad = t.frame_rate = 0.0;
  o.uncertainty.refine_mesh = o.uncertainty.refine_step = false;
  return o;
}

// Refits converged far below the sensitivities they check.
FitOptions without_budget() {
  FitOptions o;
  o.uncertainty.enabled = false;
  o.function_tolerance = o.parameter_tolerance = 1e-14;
  return o;
}

double component(const FitSummary& s, const std::string& name, const std::string& parameter) {
  const UncertaintyComponent* c = s.uncertainty.find(name);
  EXPECT_NE(c, nullptr) << name;
  return c ? c->std[s.uncertainty.index(parameter)] : NAN;
}

// The track with its times scaled, its coordinates scaled, turned by `angle` about z and moved by
// `dy` along y: what a frame rate, a calibration scale, angle and origin off by that much give.
MeasuredPath transformed(MeasuredPath m, double time_factor, double scale, double angle = 0.0, double dy = 0.0) {
  for (double& t : m.t_s) t *= time_factor;
  for (size_t k = 0; k < m.size(); ++k) {
    const double x = scale * m.x_m[k], y = scale * m.y_m[k];
    m.x_m[k] = std::cos(angle) * x - std::sin(angle) * y;
    m.y_m[k] = std::sin(angle) * x + std::cos(angle) * y + dy;
  }
  return m;
}

struct Refits {
  double e_plus, e_minus, a_plus, a_minus;
};

// Checks a component of E and alpha against half the difference of the refits at +- its tolerance:
// 5 % (the refits' nonlinearity over +-1 sigma and their convergence), plus 1e5 Pa and 2e-6 1/s
// (1e-4 of the smallest ones checked), plus of_total times the parameter's total std.
void expect_matches(const FitSummary& s, const std::string& name, const Refits& r, double of_total = 0.0) {
  const double de = 0.5 * (r.e_plus - r.e_minus), da = 0.5 * (r.a_plus - r.a_minus);
  const double ce = component(s, name, "youngs_modulus_pa"), ca = component(s, name, "alpha_per_s");
  std::printf("  %-12s E: budget %+.4e Pa, refits %+.4e Pa;  alpha: budget %+.3e, refits %+.3e 1/s\n", name.c_str(),
              ce, de, ca, da);
  EXPECT_NEAR(ce, de, 0.05 * std::abs(de) + 1e5 + of_total * s.youngs_modulus_std_pa) << name;
  EXPECT_NEAR(ca, da, 0.05 * std::abs(da) + 2e-6 + of_total * s.alpha_std_per_s) << name;
}

Refits refits_of(const FitSummary& plus, const FitSummary& minus) {
  return Refits{plus.youngs_modulus_pa, minus.youngs_modulus_pa, plus.alpha_per_s, minus.alpha_per_s};
}

// A structure input's component against the refits of `nominal` with the input at +-delta.
template <class Experiment>
void expect_refits_match(const FitSummary& s, const Experiment& nominal, const MeasuredPath& track,
                         const std::string& input, double delta, double of_total = 0.0) {
  auto refit = [&](double d) {
    Experiment e = nominal;
    perturb_spec(&e.structure, input, d);
    return fit(e, track, without_budget());
  };
  expect_matches(s, input, refits_of(refit(delta), refit(-delta)), of_total);
}

TEST(FitUncertainty, InputSensitivitiesMatchWholeRefits) {
  // Damped enough (alpha 0.3 1/s: the amplitude falls by 36 % in 3 s) for alpha to be determined
  // well below its sensitivities.
  ancf::BeamExperiment truth = testing::paper_case(4, 3.0);
  truth.structure.damping.alpha_per_s = 0.3;
  const MeasuredPath track = testing::synthetic_track(truth, 100.0, 3.0, 0.0, 1e-4, 1);
  FitOptions o = exact_inputs();
  o.function_tolerance = o.parameter_tolerance = 1e-14;
  SpecTolerances& t = o.uncertainty.tolerances;
  t.length_m = 4e-4;  // 0.1 %: E moves 0.4 %, where the least squares is still nearly linear
  t.tip_mass_kg = 2e-5;
  t.frame_rate = 1e-3;
  t.scale = 2e-3;
  t.angle_rad = 2e-3;
  t.origin_m = 2e-4;
  const FitSummary s = fit(truth, track, o);
  ASSERT_TRUE(s.trusted()) << s.brief_report();
  auto refit_track = [&](double time_factor, double scale, double angle = 0.0, double dy = 0.0) {
    return fit(truth, transformed(track, time_factor, scale, angle, dy), without_budget());
  };
  expect_refits_match(s, truth, track, "length_m", 4e-4);
  // The sanitized build checks one simulated and one measurement input (each refit is ~10 s there).
  if (!testing::sanitized()) {
    expect_refits_match(s, truth, track, "tip_mass_kg", 2e-5);
    expect_matches(s, "frame_rate", refits_of(refit_track(1 + 1e-3, 1.0), refit_track(1 - 1e-3, 1.0)));
    expect_matches(s, "angle_rad", refits_of(refit_track(1.0, 1.0, 2e-3), refit_track(1.0, 1.0, -2e-3)));
    expect_matches(s, "origin_y_m", refits_of(refit_track(1.0, 1.0, 0.0, 2e-4), refit_track(1.0, 1.0, 0.0, -2e-4)));
  }
  expect_matches(s, "scale", refits_of(refit_track(1.0, 1 + 2e-3), refit_track(1.0, 1 - 2e-3)));
  // The total is the root-sum-square of the components, and the inputs dominate the white noise.
  const Eigen::VectorXd total = s.uncertainty.total();
  EXPECT_DOUBLE_EQ(s.youngs_modulus_std_pa, total[0]);
  EXPECT_GT(s.youngs_modulus_std_pa, 10 * s.uncertainty.white_noise_std[0]);
}

TEST(FitUncertainty, InputSensitivitiesMatchWholeRefitsOnALargeReleaseWithTheModelOff) {
  // The paper's large release (straight, under gravity) from a 16-element beam whose length,
  // diameter, density and tip mass are off the nominal by about their tolerances, fitted with the
  // nominal 8-element model: the residuals at the optimum are five times the noise, and the least
  // squares' curvature has a large part from them that the linearisation J^T J leaves out. There the
  // linearised components were wrong (alpha's sensitivity to the diameter -1.4e-4 1/s against the
  // refits' +2.0e-5, and the coverage study's large releases had E's 30-45 % small); the budget's
  // refits must match whole refits, within the same bounds as above plus 1 % of the total: an input
  // under a tenth of every total keeps its linearised component (the density here: alpha's 1.5e-5
  // against the refits' 2.2e-5 1/s, 0.4 % of alpha's total 1.6e-3).
  if (testing::sanitized()) GTEST_SKIP() << "Release only (200 s there; the refits run in the test above)";
  ancf::BeamExperiment truth = testing::paper_case(16, 6.0);
  truth.structure.length_m *= 1 - 1e-3;
  truth.structure.section = ancf::CrossSection::circle(1e-3 * (1 + 2e-3));
  truth.structure.density_kg_m3 *= 1 + 5e-3;
  truth.structure.tip_body->mass_kg *= 1 - 1e-3;
  truth.structure.youngs_modulus_pa = 1.95e11;
  truth.structure.damping.alpha_per_s = 0.1;
  const MeasuredPath track = testing::synthetic_track(truth, 200.0, 6.0, 0.0, 1e-4, 5);
  const ancf::BeamExperiment nominal = testing::paper_case(8, 6.0);
  FitOptions o = exact_inputs();
  o.uncertainty.tolerances.length_m = 4e-4;
  o.uncertainty.tolerances.diameter_m = 2e-6;
  o.uncertainty.tolerances.density_kg_m3 = 40;
  o.uncertainty.tolerances.tip_offset_m = 5e-4;
  const FitSummary s = fit(nominal, track, o);
  ASSERT_TRUE(s.trusted()) << s.brief_report();
  ASSERT_GT(s.rms_residual_m, 4e-4) << "the model must be off the data (the noise is 1e-4 m)";
  const double of_total = 0.01;
  std::printf("  totals: E %.4e Pa, alpha %.3e 1/s\n", s.youngs_modulus_std_pa, s.alpha_std_per_s);
  expect_refits_match(s, nominal, track, "diameter_m", 2e-6, of_total);
  expect_refits_match(s, nominal, track, "length_m", 4e-4, of_total);
  expect_refits_match(s, nominal, track, "density_kg_m3", 40, of_total);
  expect_refits_match(s, nominal, track, "tip_offset_n_m", 5e-4, of_total);
}

TEST(FitUncertainty, PlateInputSensitivitiesMatchWholeRefits) {
  // The plate's own inputs (thickness, width) through the same refits: a 3D track from a 4 x 2 plate
  // 1 % thicker than the nominal, fitted with the nominal 2 x 1 model (off the data by its mesh and
  // its thickness), against whole refits, within the bounds above.
  if (testing::sanitized()) GTEST_SKIP() << "Release only (five plate fits)";
  ancf::PlateExperiment truth = testing::paper_plate(4, 2);
  truth.structure.thickness_m *= 1.01;
  const MeasuredPath track = testing::synthetic_plate_track(truth, 250, 1.5, 1e-4, 7);
  const ancf::PlateExperiment nominal = testing::paper_plate(2, 1);
  FitOptions o = exact_inputs();
  o.uncertainty.tolerances.thickness_m = 4e-6;
  o.uncertainty.tolerances.width_m = 1e-3;
  const FitSummary s = fit(nominal, track, o);
  ASSERT_TRUE(s.trusted()) << s.brief_report();
  expect_refits_match(s, nominal, track, "thickness_m", 4e-6);
  expect_refits_match(s, nominal, track, "width_m", 1e-3);
}

TEST(FitUncertainty, DiscretisationMatchesARefitOnTheRefinedMesh) {
  // A track from a 16-element beam fitted with 4 elements: the component (one linearised step on
  // 8 elements) against the 8-element refit, within 10 % (the linearisation of a 0.1 % shift).
  const ancf::BeamExperiment truth = testing::paper_case(16, 3.0);
  const MeasuredPath track = testing::synthetic_track(truth, 100.0, 3.0, 0.0, 1e-4, 2);
  FitOptions o = exact_inputs();
  o.uncertainty.refine_mesh = true;
  const FitSummary coarse = fit(testing::paper_case(4, 3.0), track, o);
  const FitSummary fine = fit(testing::paper_case(8, 3.0), track, without_budget());
  const double de = fine.youngs_modulus_pa - coarse.youngs_modulus_pa;
  const double ce = component(coarse, "discretisation", "youngs_modulus_pa");
  std::printf("  E: 4 elements %.6e, 8 elements %.6e (shift %+.4e), budget %+.4e Pa\n", coarse.youngs_modulus_pa,
              fine.youngs_modulus_pa, de, ce);
  EXPECT_NEAR(ce, de, 0.1 * std::abs(de));
  EXPECT_GT(std::abs(de), 1e-4 * coarse.youngs_modulus_pa) << "the mesh must matter for the test to mean something";
}

TEST(FitUncertainty, TimeStepMatchesARefitAtHalfTheStep) {
  // A track from the 8-element beam at 0.25 ms fitted with 2 ms steps: the component (one
  // linearised step at 1 ms) against the refit at 1 ms, within 15 % (measured: E 6 %, alpha 11.5 %;
  // the method's numerical damping of mode 1 lowers alpha by 1.7e-3 1/s at 2 ms). From 4 ms, where
  // steps are split where Newton fails, the linearised step gave a third of the refit's shift.
  ancf::BeamExperiment truth = testing::paper_case(8, 3.0);
  truth.simulation.integrator.step_s = 2.5e-4;
  const MeasuredPath track = testing::synthetic_track(truth, 100.0, 3.0, 0.0, 1e-4, 3);
  FitOptions o = exact_inputs();
  o.uncertainty.refine_step = true;
  ancf::BeamExperiment model = testing::paper_case(8, 3.0);
  model.simulation.integrator.step_s = 2e-3;
  const FitSummary coarse = fit(model, track, o);
  model.simulation.integrator.step_s = 1e-3;
  const FitSummary fine = fit(model, track, without_budget());
  for (const char* p : {"youngs_modulus_pa", "alpha_per_s"}) {
    const double v_coarse = p[0] == 'y' ? coarse.youngs_modulus_pa : coarse.alpha_per_s;
    const double v_fine = p[0] == 'y' ? fine.youngs_modulus_pa : fine.alpha_per_s;
    const double c = component(coarse, "time_step", p);
    std::printf("  %s: 2 ms %.6e, 1 ms %.6e (shift %+.4e), budget %+.4e\n", p, v_coarse, v_fine, v_fine - v_coarse, c);
    EXPECT_NEAR(c, v_fine - v_coarse, 0.15 * std::abs(v_fine - v_coarse)) << p;
  }
  EXPECT_GT(std::abs(fine.youngs_modulus_pa - coarse.youngs_modulus_pa), 2e-5 * coarse.youngs_modulus_pa)
      << "the step must matter for the test to mean something";
  // With every input exact the time step carries most of alpha's budget: the warning names a
  // smaller step (the h^2 rule: 2 ms / sqrt(4/3 * 1.5e-3 / max(stat, total / 3)) < 2 ms).
  bool warned = false;
  for (const Warning& w : coarse.warnings)
    if (w.code == "time_step" && w.concerns == "alpha_per_s") {
      warned = true;
      const size_t at = w.text.find("simulation.step_s = ");
      ASSERT_NE(at, std::string::npos) << w.text;
      EXPECT_LT(std::stod(w.text.substr(at + 20)), 2e-3) << w.text;
    }
  EXPECT_TRUE(warned);
}

// Adds AR(1) noise (innovation std s, coefficient rho) to x and y.
MeasuredPath with_ar1_noise(MeasuredPath m, double rho, double s, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, s);
  double ex = g(rng) / std::sqrt(1 - rho * rho), ey = g(rng) / std::sqrt(1 - rho * rho);
  for (size_t k = 0; k < m.size(); ++k) {
    if (k > 0) {
      ex = rho * ex + g(rng);
      ey = rho * ey + g(rng);
    }
    m.x_m[k] += ex;
    m.y_m[k] += ey;
  }
  return m;
}

TEST(FitUncertainty, StatisticalPartMatchesTheScatterOfRepeatedFits) {
  // Tracker-like noise correlated over ~10 frames (rho 0.9 at 100 fps): the white-noise standard
  // error of E is ~3.5 times too small. Over N realisations the robust one must be within
  // [0.65, 1.5] of the fitted E's scatter (the scatter's own relative std is 1/sqrt(2(N-1)): 13 %
  // for N = 30; the estimator's bias a few %). Measured: 1.20 (over 150 fits 1.04); with the kernel
  // alone, before the residuals' AR(1) part was moved into the Jacobian, 0.89 (0.74 over 150).
  // A statistical check needs its 30 fits; the sanitizers see the same code in the tests above.
  if (testing::sanitized()) GTEST_SKIP() << "30 fits: Release only";
  const int N = 30;
  const ancf::BeamExperiment truth = testing::paper_case(4, 3.0);
  const MeasuredPath clean = testing::synthetic_track(truth, 100.0, 3.0, 0.0, 0.0, 0);
  const FitOptions o = exact_inputs();
  double sum = 0, sum2 = 0, robust = 0, white = 0;
  for (int k = 0; k < N; ++k) {
    const FitSummary s = fit(truth, with_ar1_noise(clean, 0.9, 1e-4, 100 + k), o);
    sum += s.youngs_modulus_pa;
    sum2 += s.youngs_modulus_pa * s.youngs_modulus_pa;
    robust += s.youngs_modulus_std_pa / N;
    white += s.uncertainty.white_noise_std[0] / N;
  }
  const double scatter = std::sqrt((sum2 - sum * sum / N) / (N - 1));
  std::printf("  E over %d fits: scatter %.4e Pa, robust std %.4e (%.2f), white-noise std %.4e (%.2f)\n", N, scatter,
              robust, robust / scatter, white, white / scatter);
  EXPECT_GT(robust / scatter, 0.65);
  EXPECT_LT(robust / scatter, 1.5);
  EXPECT_LT(white / scatter, 0.6);
}

}  // namespace
}  // namespace flexid::identify
