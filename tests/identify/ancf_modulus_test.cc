// E from f1 by the experiment's ANCF model (the plate here; the beam in youngs_modulus_test.cc):
// against the CFFF plate's Ritz frequency (no gravity, a reference that is not this code), the exact
// sqrt(E) scaling without gravity, and a known E with gravity whose f1 is computed here directly from
// ancf (static equilibrium + linearized_modes).
#include "flexid/identify/ancf_modulus.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "flexid/ancf/modal.h"
#include "flexid/ancf/statics.h"
#include "flexid/identify/modulus_estimates.h"
#include "plate_test_util.h"

namespace flexid::identify {
namespace {

// A bare CFFF plate a/b = 400/204, nu = 0.3: lambda_1 = omega a^2 sqrt(rho h / D) = 3.4403 (Ritz,
// the reference of test_ancf_plate), D = E h^3 / (12 (1 - nu^2)). The 4 x 2 mesh is 0.24 % stiff in f1
// (docs/ancf.md, plate validation), so E from the Ritz f1 at 200 GPa comes out ~0.48 % low: 1 %.
TEST(AncfModulus, PlateBarePlateNoGravityAgainstRitz) {
  ancf::PlateSpec s = testing::paper_plate(4, 2).structure;
  s.tip_body.reset();
  s.gravity_m_s2.setZero();
  const double E = 2e11, nu = 0.3, h = s.thickness_m, a = s.length_m;
  const double D = E * h * h * h / (12 * (1 - nu * nu));
  const double f1 = 3.4403 / (a * a) * std::sqrt(D / (s.density_kg_m3 * h)) / (2 * M_PI);
  const AncfModulus m = ancf_youngs_modulus<ancf::PlateModel>(s, f1);
  std::printf("  Ritz f1 %.5f Hz -> E %.6e Pa (%+.3f %%)\n", f1, m.youngs_modulus_pa, 100 * (m.youngs_modulus_pa / E - 1));
  EXPECT_NEAR(m.youngs_modulus_pa, E, 0.01 * E);
  EXPECT_DOUBLE_EQ(m.youngs_modulus_pa, m.no_gravity_pa);
}

// Without gravity (K linear in E, M independent of it) omega ~ sqrt(E): 10 % more frequency is
// exactly 21 % more E, to round-off (1e-9), with the 400 g tip body too.
TEST(AncfModulus, PlateNoGravityScalesExactlyAsFrequencySquared) {
  ancf::PlateSpec s = testing::paper_plate(2, 1).structure;
  s.gravity_m_s2.setZero();
  const double e1 = ancf_youngs_modulus<ancf::PlateModel>(s, 0.8).youngs_modulus_pa;
  const double e2 = ancf_youngs_modulus<ancf::PlateModel>(s, 0.88).youngs_modulus_pa;
  EXPECT_NEAR(e2 / e1, 1.21, 1.21e-9);
  // And E at the model's own f1 is the model's E.
  const double f = ancf_first_frequency<ancf::PlateModel>(s, 2e11).f1_hz;
  EXPECT_NEAR(ancf_youngs_modulus<ancf::PlateModel>(s, f).youngs_modulus_pa, 2e11, 2e11 * 1e-9);
}

// With gravity: the paper's plate (400 g, sagging ~0.25 m) at a known E = 215 GPa; f1 computed here
// from ancf (the equilibrium by solve_static, the first mode by linearized_modes); the estimate starts
// from the yaml's 200 GPa and the no-gravity step. The root find stops at |ln f - ln f1| < 1e-7, so E
// is within 1e-7 / (d ln f / d ln E) relative: 1e-5 covers a slope down to 0.01.
TEST(AncfModulus, PlateGravityAwareRecoversAKnownModulus) {
  const ancf::PlateExperiment ex = testing::paper_plate(4, 2);
  const double E_true = 2.15e11;
  ancf::PlateSpec truth = ex.structure;
  truth.material = ancf::PlateMaterial::isotropic(E_true, 0.3);
  const ancf::PlateModel model(truth);
  const ancf::Parameters<double> p = model.nominal_parameters();
  const Eigen::VectorXd q = ancf::solve_static<ancf::PlateModel, double>(model, p, ancf::PlateLoad{},
                                                                        model.reference_configuration(), ex.simulation.statics);
  const double f1 = ancf::linearized_modes(model, q, p, 1).front().f_hz;
  const AncfModulus m = ancf_youngs_modulus<ancf::PlateModel>(ex.structure, f1, ex.simulation.statics);
  std::printf("  f1 %.6f Hz at E %.4e: E %.8e Pa, no-gravity step %.4e Pa, slope %.4f, %d evaluations, sag %.4f m\n", f1,
              E_true, m.youngs_modulus_pa, m.no_gravity_pa, m.log_slope, m.evaluations, m.marker_sag_m);
  EXPECT_NEAR(m.youngs_modulus_pa, E_true, 1e-5 * E_true);
  EXPECT_GT(m.marker_sag_m, 0.2);  // docs/ancf.md: 0.2532 m at 200 GPa
  EXPECT_GT(m.log_slope, 0.0);
  EXPECT_LT(m.log_slope, 0.5);     // gravity's stiffening makes f1 less sensitive to E
  // The gravity-free step is far off for this plate (gravity raises f1 by ~45 %).
  EXPECT_GT(std::abs(m.no_gravity_pa / E_true - 1), 0.2);
  const std::vector<ModulusEstimate> est =
      ancf_modulus_estimates<ancf::PlateModel>(ex.structure, f1, 0.001 * f1, ex.simulation.statics, true);
  ASSERT_EQ(est.size(), 2u);
  EXPECT_EQ(est.back().method, "ancf_plate_gravity_equilibrium");
  EXPECT_DOUBLE_EQ(est.back().youngs_modulus_pa, m.youngs_modulus_pa);
  // sigma_E / E = sigma_f / (f slope).
  EXPECT_NEAR(est.back().std_pa / m.youngs_modulus_pa, 0.001 / m.log_slope, 1e-9);
}

// identify's plate E carries the plate's inputs: without gravity and tip body the Kirchhoff plate's
// omega_1 = (lambda / a^2) sqrt(E h^2 / (12 (1 - nu^2) rho)), so E ~ rho exactly and E ~ h^-2 (the
// flat plate's bending decouples from its membrane): the density component is E sigma_rho / rho and
// the thickness one -2 E sigma_h / h (1 + 2 (sigma_h / h)^2 from the central difference of h^-2),
// to 1e-5 of E (measured 1.4e-6: the eigenproblems' accuracy, 0.1 % of the components). With gravity and the 400 g tip body, a heavier tip needs a stiffer plate
// for the same f1 (the component is positive), the gravity-aware components (to first order in
// ln f1) match the root find at the moved spec, and the total is the root-sum-square.
TEST(AncfModulus, PlateEstimatesCarryThePlatesInputs) {
  ancf::PlateExperiment bare = testing::paper_plate(2, 1);
  bare.structure.tip_body.reset();
  bare.structure.gravity_m_s2.setZero();
  SpecTolerances tol;
  tol.density_kg_m3 = 0.01 * 7850;  // 1 %; the thickness takes its default, 0.2 %
  const double f1 = ancf_first_frequency<ancf::PlateModel>(bare.structure, 2e11).f1_hz;
  const std::vector<ModulusEstimate> b = youngs_modulus_estimates(ancf::AnyExperiment(bare), f1, 0.001 * f1, tol);
  ASSERT_EQ(b.size(), 1u);
  const UncertaintyBudget& u = b[0].budget;
  for (const char* n : {"length_m", "width_m", "thickness_m", "density_kg_m3"}) EXPECT_NE(u.find(n), nullptr) << n;
  const double E = b[0].youngs_modulus_pa, eps = 0.002;
  EXPECT_NEAR(u.find("density_kg_m3")->std[0], 0.01 * E, 1e-5 * E);
  EXPECT_NEAR(u.find("thickness_m")->std[0], -2 * eps * (1 + 2 * eps * eps) * E, 1e-5 * E);
  EXPECT_NEAR(b[0].std_pa, u.total()[0], 1e-12 * E);
  EXPECT_GT(b[0].std_from_geometry_pa, 0.01 * E);

  const ancf::PlateExperiment ex = testing::paper_plate(2, 1);
  const double f1g = ancf_first_frequency<ancf::PlateModel>(ex.structure, 2e11, ex.simulation.statics).f1_hz;
  const std::vector<ModulusEstimate> g = youngs_modulus_estimates(ancf::AnyExperiment(ex), f1g, 0.001 * f1g, tol);
  const ModulusEstimate& best = g.back();
  EXPECT_EQ(best.method, "ancf_plate_gravity_equilibrium");
  EXPECT_NEAR(best.youngs_modulus_pa, 2e11, 2e11 * 1e-5);
  // The gravity-aware components to first order against the root find at the moved specs: 1 %
  // (measured 0.1-0.12 %).
  for (const char* name : {"tip_mass_kg", "length_m", "thickness_m"}) {
    const UncertaintyComponent* c = best.budget.find(name);
    ASSERT_NE(c, nullptr) << name;
    const double s = c->input_std;
    ancf::PlateSpec a = ex.structure, m = ex.structure;
    perturb_spec(&a, name, s);
    perturb_spec(&m, name, -s);
    const double d = 0.5 * (ancf_youngs_modulus<ancf::PlateModel>(a, f1g, ex.simulation.statics).youngs_modulus_pa -
                            ancf_youngs_modulus<ancf::PlateModel>(m, f1g, ex.simulation.statics).youngs_modulus_pa);
    std::printf("  %-12s budget %+.4e Pa, root finds %+.4e Pa\n", name, c->std[0], d);
    EXPECT_NEAR(c->std[0], d, 0.01 * std::abs(d)) << name;
  }
  EXPECT_GT(best.budget.find("tip_mass_kg")->std[0], 0.0);
  const UncertaintyComponent* dc = best.budget.find("discretisation");
  ASSERT_NE(dc, nullptr);
  EXPECT_GT(dc->std[0], 0.0);  // the coarse mesh is too stiff: the finer one needs a larger E for f1
}

// The plate's discretisation component, to first order in ln f1, against the root find on the mesh
// refined twice in each direction: the paper's 4 x 2 plate (E moves by 0.36 %) within 3 % (measured
// 1.8 %). (From
// 2 x 1 to 4 x 2 E moves by 7 % and the first-order shift is 26 % too large: a mesh that coarse
// is far outside the linear range, and the component says so by its size.)
TEST(AncfModulus, PlateDiscretisationMatchesTheRootFindOnTheRefinedMesh) {
  if (std::getenv("FLEXID_SANITIZED")) GTEST_SKIP() << "an 8 x 4 plate's root find: Release only";
  const ancf::PlateExperiment ex = testing::paper_plate(4, 2);
  const double f1 = ancf_first_frequency<ancf::PlateModel>(ex.structure, 2e11, ex.simulation.statics).f1_hz;
  const std::vector<ModulusEstimate> g =
      youngs_modulus_estimates(ancf::AnyExperiment(ex), f1, 0.001 * f1, SpecTolerances::exact());
  const ModulusEstimate& best = g.back();
  ancf::PlateSpec fine = ex.structure;
  fine.elements_x = 8;
  fine.elements_y = 4;
  const double d_fine =
      ancf_youngs_modulus<ancf::PlateModel>(fine, f1, ex.simulation.statics).youngs_modulus_pa - best.youngs_modulus_pa;
  const UncertaintyComponent* dc = best.budget.find("discretisation");
  ASSERT_NE(dc, nullptr);
  std::printf("  discretisation budget %+.4e Pa, root find %+.4e Pa\n", dc->std[0], d_fine);
  EXPECT_NEAR(dc->std[0], d_fine, 0.03 * std::abs(d_fine));
  EXPECT_GT(std::abs(d_fine), 1e-3 * best.youngs_modulus_pa);
  EXPECT_NEAR(best.std_pa, best.budget.total()[0], 1e-12 * best.std_pa);
}

}  // namespace
}  // namespace flexid::identify
