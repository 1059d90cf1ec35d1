// Young's modulus three ways: the paper's beam by eq. (2), the tip-body frequency equation, and the
// gravity-aware ANCF estimate on a simulated release of a sagging beam.
#include "flexid/identify/ancf_modulus.h"
#include "flexid/identify/youngs_modulus.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "flexid/ancf/experiments.h"
#include "flexid/ancf/simulate.h"
#include "flexid/identify/modal_identification.h"

namespace flexid::identify {
namespace {

ancf::CantileverSpec paper_beam() {
  ancf::CantileverSpec s;
  s.length_m = 0.4;
  s.section = ancf::CrossSection::circle(1e-3);
  s.density_kg_m3 = 7850;
  s.youngs_modulus_pa = 2e11;
  s.elements = 8;
  return s;
}

TEST(YoungsModulusEstimate, PaperBeamBesideThePapers200GPa) {
  // f1 = 4.315 Hz, bare beam, eq. (2): 191.18 GPa (the paper reports 200 GPa; 200 GPa would need
  // f1 = 4.315 sqrt(200 / 191.18) = 4.413 Hz).
  ancf::CantileverSpec s = paper_beam();
  s.gravity_m_s2.setZero();
  const double E = youngs_modulus_bare(s, 4.315);
  std::printf("E from f1 = 4.315 Hz by eq. (2): %.2f GPa (paper: 200 GPa)\n", E / 1e9);
  EXPECT_NEAR(E / 1e9, 191.18, 0.01);
  EXPECT_EQ(youngs_modulus_tip_body(s, 4.315), E);
  // Standard errors: sigma_f / f = 1e-3 gives 2e-3 on E; a diameter tolerance of 1 % gives 2 %
  // (E ~ 1/d^2 for a circle: rho A L^4 / I = 16 rho L^4 / d^2); 1 mm length, 4 mm / 400 mm.
  SpecTolerances tol;  // the others exact (0), not their defaults
  tol.diameter_m = 1e-5;
  tol.length_m = 1e-3;
  tol.density_kg_m3 = 0.0;
  const auto est = youngs_modulus_estimates(s, 4.315, 4.315e-3, tol);
  ASSERT_EQ(est.size(), 1u);
  EXPECT_NEAR(est[0].std_from_frequency_pa / E, 2e-3, 1e-9);
  EXPECT_NEAR(est[0].std_from_geometry_pa / E, std::hypot(2 * 0.01, 4 * 0.0025), 1e-4);
}

TEST(YoungsModulusEstimate, TipBodyFrequencyEquationInvertsItself) {
  // With mu = 1 (j = 0) the root is beta L = 1.247917 (published): E from
  // omega = lambda^2 sqrt(EI / (rho A L^4)) for E = 2e11 comes back.
  ancf::CantileverSpec s = paper_beam();
  const double m_beam = s.mass_per_length_kg_m() * s.length_m;
  s.tip_body = ancf::TipBodySpec{m_beam, Eigen::Vector2d::Zero(), 0.0};
  const double lam = 1.247917;
  const double w = lam * lam * std::sqrt(2e11 * s.section.second_moment_m4() / (s.mass_per_length_kg_m() * std::pow(0.4, 4)));
  EXPECT_NEAR(youngs_modulus_tip_body(s, w / (2 * M_PI)) / 2e11, 1.0, 4e-6);  // 6 digits of lambda
}

TEST(YoungsModulusEstimate, GravityAwareRecoversTheSimulatedModulus) {
  // A 0.4 m, 1 mm wire with 5 g at its tip sags ~0.1 m under gravity; released from the equilibrium
  // under an extra 0.5 mN tip force (amplitude ~1 mm) it oscillates about the sag, stiffened by it.
  // Simulated (ANCF, generalized-alpha, 1 ms) with E = 200 GPa; identified from the marker's y. The
  // gravity-aware estimate uses the same mesh, so its error is the integrator's period error
  // (~(w dt)^2/12 < 1e-5) and the identification's: within 0.2 %. The formulas, blind to the sag,
  // are off by more than 10 %.
  ancf::BeamExperiment ex;
  ex.structure = paper_beam();
  ex.structure.tip_body = ancf::TipBodySpec{0.005, Eigen::Vector2d::Zero(), 0.0};
  ex.initial.shape = ancf::InitialShape::kStaticTipForce;
  ex.initial.tip_force_n = Eigen::Vector2d(0.0, -5e-4);
  ex.simulation.duration_s = 8.0;
  ex.simulation.integrator.step_s = 1e-3;
  ex.simulation.integrator.tolerance = 1e-10;  // Newton's error well below the period error
  const ancf::MarkerPath<double, 2> path = ancf::simulate_marker(ex);
  Signal sig;
  for (size_t i = 0; i < path.t_s.size(); ++i) {
    sig.t_s.push_back(path.t_s[i]);
    sig.frame.push_back(static_cast<long>(i));
    sig.value.push_back(path.position_m[i].y());
  }
  Identifier id;
  const Identification r = id.identify(sig);
  ASSERT_FALSE(r.modes.empty());
  const double f1 = r.modes[0].fit.f_hz;
  // The model's own first frequency at E = 200 GPa (what the simulation oscillates at).
  const double f_model = ancf_first_frequency<ancf::CantileverModel>(ex.structure, 2e11).f1_hz;
  EXPECT_NEAR(f1 / f_model, 1.0, 1e-4);
  const auto est = youngs_modulus_estimates(ex.structure, f1, r.modes[0].fit.f_std_hz);
  ASSERT_EQ(est.size(), 3u);
  for (const auto& e : est) std::printf("%-28s E = %.2f GPa (%+.4f %%)\n", e.method.c_str(), e.youngs_modulus_pa / 1e9, 100 * (e.youngs_modulus_pa / 2e11 - 1));
  EXPECT_EQ(est[2].method, "ancf_gravity_equilibrium");
  EXPECT_NEAR(est[2].youngs_modulus_pa / 2e11, 1.0, 2e-3);
  EXPECT_GT(std::abs(est[0].youngs_modulus_pa / 2e11 - 1), 0.10);
  EXPECT_GT(std::abs(est[1].youngs_modulus_pa / 2e11 - 1), 0.10);
  // The gravity-aware root find itself: exact inversion of the model's frequency.
  const AncfModulus g = ancf_youngs_modulus<ancf::CantileverModel>(ex.structure, f_model);
  EXPECT_NEAR(g.youngs_modulus_pa / 2e11, 1.0, 1e-7);
  EXPECT_GT(g.marker_sag_m, 0.05);
  EXPECT_LT(g.log_slope, 0.5);  // f grows slower than sqrt(E): gravity's share does not scale with E
}

// d ln f1 / d ln E of spec's model at E by a central difference of +-1 % in E (the reference for the
// root find's own one-sided slope).
double central_log_slope(const ancf::CantileverSpec& s, double E) {
  const double h = 1e-2;
  return std::log(ancf_first_frequency<ancf::CantileverModel>(s, E * std::exp(h)).f1_hz /
                  ancf_first_frequency<ancf::CantileverModel>(s, E * std::exp(-h)).f1_hz) / (2 * h);
}

TEST(YoungsModulusEstimate, GravityAwareRootDoesNotDependOnTheStatedModulus) {
  // A rod of the coverage study (the paper's, 32 elements, a 20 g tip 0.35 mm off its end) sags by
  // about 0.26 m; f1(E) rises monotonically. Whatever experiment.yaml states, from 150 GPa to 1 TPa
  // and the no-gravity value (414 GPa here), the root find returns the one root (f1 recomputed there
  // within 1e-7), with d ln f1 / d ln E within 5 % of a central difference of f1: the slope of its last
  // secant step was up to 12 times too large (E's std from f1 as much too small).
  ancf::CantileverSpec s = paper_beam();
  s.length_m = 0.40007384982191485, s.section = ancf::CrossSection::circle(0.0009989561721770678);
  s.density_kg_m3 = 7854.380083433944, s.elements = 32;
  s.tip_body = ancf::TipBodySpec{0.02000752633124527, Eigen::Vector2d(-0.000354062157024646, -4.9977351490692894e-05), 0.0};
  const double f1 = 1.0815;
  s.youngs_modulus_pa = 2e11;
  const double root = ancf_youngs_modulus<ancf::CantileverModel>(s, f1).youngs_modulus_pa;
  EXPECT_NEAR(ancf_first_frequency<ancf::CantileverModel>(s, root).f1_hz / f1, 1.0, 1e-7);
  const double slope = central_log_slope(s, root);
  const double no_gravity = ancf_youngs_modulus<ancf::CantileverModel>(s, f1).no_gravity_pa;
  for (double stated : {no_gravity, 1.5e11, 4.15e11, 1e12, root}) {
    s.youngs_modulus_pa = stated;
    const AncfModulus m = ancf_youngs_modulus<ancf::CantileverModel>(s, f1);
    std::printf("  stated %.3e Pa: E %.6e Pa, slope %.4f (central difference %.4f)\n", stated, m.youngs_modulus_pa,
                m.log_slope, slope);
    EXPECT_NEAR(m.youngs_modulus_pa / root, 1.0, 1e-6) << stated;
    EXPECT_NEAR(m.log_slope / slope, 1.0, 0.05) << stated;
  }
}

TEST(YoungsModulusEstimate, GravityAwareConvergesWhenStartedAtTheRoot) {
  // A rod of the coverage study stated at its true E and given its own f1: the secant starts on the
  // root, where g = ln f1(E) - ln f1 is the static solve's noise (~1e-7 on 32 elements, above the
  // 1e-8 tolerance) and its steps measure that noise: `flexid identify` of this rod's clean decay at
  // 1.0889617294 Hz gave up after 40 evaluations, and 1e-7 off it the last secant slope was 0.46 or
  // 0.11 (0.148). Now: E within 1e-5 of the truth and the slope within 3 % of a central difference.
  ancf::CantileverSpec s = paper_beam();
  s.length_m = 0.39973614218784836, s.section = ancf::CrossSection::circle(0.000997386860052895);
  s.density_kg_m3 = 7857.35952875716, s.elements = 32;
  s.tip_body = ancf::TipBodySpec{0.0200069418086476, Eigen::Vector2d(-0.00033332406775748557, 2.2313766116885936e-05), 0.0};
  s.youngs_modulus_pa = 197349434844.61002;
  const double f1 = ancf_first_frequency<ancf::CantileverModel>(s, s.youngs_modulus_pa).f1_hz;
  const double slope = central_log_slope(s, s.youngs_modulus_pa);
  for (double f : {f1, 1.0889617294383098, 1.0889617294383098 * (1 + 1e-7), 1.0889617294383098 * (1 - 1e-7)}) {
    const AncfModulus m = ancf_youngs_modulus<ancf::CantileverModel>(s, f);
    std::printf("  f %.10f: E %.8e Pa after %d evaluations, slope %.4f\n", f, m.youngs_modulus_pa, m.evaluations,
                m.log_slope);
    EXPECT_NEAR(m.youngs_modulus_pa / s.youngs_modulus_pa, 1.0, 1e-5);  // f within 1.5e-7 of f1: E within 1e-6
    EXPECT_NEAR(m.log_slope / slope, 1.0, 0.03);
  }
}

}  // namespace
}  // namespace flexid::identify
