// The plate's Newton machinery against references that are not the code under test: the block
// Cholesky solver against Eigen's dense LLT (a residual check), the split tangent against the
// whole one, the residual's inertia against the assembled mass matrix, and the reused bending
// tangent against runs with an exact Newton matrix (the converged motion must not change).
#include <cmath>
#include <cstdlib>
#include <memory>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "flexid/ancf/generalized_alpha.h"
#include "flexid/ancf/plate_model.h"
#include "flexid/ancf/statics.h"

namespace flexid::ancf {
namespace {

PlateSpec paper_plate(int nx, int ny) {
  PlateSpec s;
  s.length_m = 0.4;
  s.width_m = 0.204;
  s.thickness_m = 0.4e-3;
  s.density_kg_m3 = 7850;
  s.material = PlateMaterial::isotropic(2e11, 0.3);
  s.elements_x = nx;
  s.elements_y = ny;
  s.tip_body = PlateTipBodySpec{0.4, 0.02, Eigen::Vector3d(0.01, 0.005, 0.0), Eigen::Matrix3d::Identity() * 1e-5};
  return s;
}

// A deformed, non-symmetric state: every coordinate moved by ~1 % of its scale.
Eigen::VectorXd deformed(const PlateModel& model, double amount = 0.01) {
  Eigen::VectorXd q = model.reference_configuration();
  for (int i = 0; i < q.size(); ++i) q[i] += amount * std::sin(1.7 * i + 0.3) * model.coordinate_scale()[i];
  return q;
}

// The normwise backward error |A x - b| / (|A| |x|) of the solver's x (Frobenius |A|): a stable
// Cholesky keeps it at a small multiple of n u = 180 x 1.1e-16, whatever cond(A).
double relative_residual(const PlateModel::Matrix& a, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return (a * x - b).norm() / (a.norm() * x.norm());
}

TEST(PlateSolver, BlockCholeskySolvesTheIterationMatrix) {
  // Generalized-alpha's matrix at a 1 ms step: M + c_v (alpha M) + c_q K at a deformed state. The
  // block size is a row of nodes across the width, 12 (ny + 1); the solution's backward error must
  // be round-off (below 1e-13, about 5 n u) and it must agree with a dense LLT solve to 1e-8
  // (cond(A) ~ 1e7 here).
  for (const auto& mesh : {std::pair{4, 2}, std::pair{3, 3}, std::pair{2, 1}}) {
    const PlateModel model(paper_plate(mesh.first, mesh.second));
    PlateModel::Matrix S = model.make_matrix();
    Parameters<double> p = model.nominal_parameters();
    p.alpha_per_s = 0.05;
    // At the equilibrium under gravity and a skew tip force (a random state can be unstable: its
    // membrane prestress makes K indefinite, and the dense LLT of the check would fail).
    PlateLoad load;
    load.force = model.point_force(0.02, Eigen::Vector3d(0.0, -1.0, 0.3));
    const Eigen::VectorXd q = solve_static<PlateModel, double>(model, p, load, model.reference_configuration());
    model.iteration_matrix(q, 1.0, 5.3e-4, 2.6e-7, p, 1.0, &S);
    PlateSolver solver;
    ASSERT_TRUE(solver.factorize(S));
    EXPECT_EQ(solver.block_size(), 12 * (mesh.second + 1)) << mesh.first << " x " << mesh.second;
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(model.num_dofs(), -1.0, 2.0).array().sin();
    Eigen::VectorXd x = b;
    solver.solve_in_place(x);
    EXPECT_LT(relative_residual(S, x, b), 1e-13);
    const Eigen::MatrixXd D(S);
    const Eigen::VectorXd xd = D.llt().solve(b);
    EXPECT_LT((x - xd).norm(), 1e-8 * xd.norm());
    // Several right-hand sides at once (the Jet parts of a fit).
    Eigen::MatrixXd B(model.num_dofs(), 3);
    B << b, b.reverse(), b.cwiseProduct(b);
    Eigen::MatrixXd X = B;
    solver.solve_in_place(X);
    for (int c = 0; c < 3; ++c) EXPECT_LT(relative_residual(S, X.col(c), B.col(c)), 1e-13);
  }
}

TEST(PlateSolver, IndefiniteMatrixFallsBackToSparseLDLT) {
  // A symmetric matrix with negative eigenvalues (M - 10^3 K: the block Cholesky must fail) is still
  // solved, by the sparse LDL^T, and a positive definite one afterwards by the blocks again.
  const PlateModel model(paper_plate(4, 2));
  PlateModel::Matrix S = model.make_matrix(), P = model.make_matrix();
  model.iteration_matrix(model.reference_configuration(), 1.0, 0.0, -1e-3, model.nominal_parameters(), 1.0, &S);
  model.iteration_matrix(model.reference_configuration(), 1.0, 0.0, 1e-6, model.nominal_parameters(), 1.0, &P);
  PlateSolver solver;
  ASSERT_TRUE(solver.factorize(S));
  EXPECT_EQ(solver.block_size(), 0);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(model.num_dofs(), 0.5, 1.5);
  Eigen::VectorXd x = b;
  solver.solve_in_place(x);
  EXPECT_LT(relative_residual(S, x, b), 1e-13);
  ASSERT_TRUE(solver.factorize(P));
  EXPECT_EQ(solver.block_size(), 36);
  x = b;
  solver.solve_in_place(x);
  EXPECT_LT(relative_residual(P, x, b), 1e-13);
}

TEST(PlateSolver, SnapshotSolvesWithTheFactorisationItWasTakenFrom) {
  // What a derivative thread's Jet run iterates with (its double leader's Newton matrix): a snapshot
  // of the block factorisation solves A x = b to round-off (the backward error against A) and keeps
  // doing so after the original is refactorised with another matrix; the sparse LDL^T (not
  // copyable) gives none.
  const PlateModel model(paper_plate(4, 2));
  PlateModel::Matrix A = model.make_matrix(), B = model.make_matrix(), S = model.make_matrix();
  const Parameters<double> p = model.nominal_parameters();
  model.iteration_matrix(model.reference_configuration(), 1.0, 0.0, 1e-6, p, 1.0, &A);
  model.iteration_matrix(deformed(model), 1.0, 0.0, 1e-7, p, 1.0, &B);
  model.iteration_matrix(model.reference_configuration(), 1.0, 0.0, -1e-3, p, 1.0, &S);
  PlateSolver solver;
  EXPECT_EQ(solver.snapshot(), nullptr);  // nothing factorised yet
  ASSERT_TRUE(solver.factorize(A));
  const std::shared_ptr<const PlateSolver> copy = solver.snapshot();
  ASSERT_NE(copy, nullptr);
  EXPECT_GT(copy->memory_bytes(), 7 * 36 * 36 * sizeof(double));  // 4 diagonal and 3 off-diagonal blocks
  ASSERT_TRUE(solver.factorize(B));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(model.num_dofs(), -1.0, 2.0).array().cos();
  Eigen::VectorXd x = b, y = b;
  copy->solve_in_place(x);
  solver.solve_in_place(y);
  EXPECT_LT(relative_residual(A, x, b), 1e-13);
  EXPECT_LT(relative_residual(B, y, b), 1e-13);
  EXPECT_GT((x - y).norm(), 1e-3 * x.norm());  // the two matrices differ: the check can fail
  ASSERT_TRUE(solver.factorize(S));
  EXPECT_EQ(solver.block_size(), 0);
  EXPECT_EQ(solver.snapshot(), nullptr);
}

TEST(PlateElement, MembraneAndBendingTangentsSumToTheWholeOne) {
  // split_forces' parts against the whole analytic tangent (itself checked against central
  // differences in plate_element_test): equal to round-off, and the forces unchanged.
  const PlateModel model(paper_plate(2, 1));
  const Vector48<double> e = model.element_coordinates<double>(deformed(model, 0.05), 1);
  Vector48<double> f_whole, f_split;
  MatrixXT<double> k_whole;
  model.element().elastic_forces<double>(e, &f_whole, &k_whole);
  PlateElement::Matrix48 km, kb;
  model.element().split_forces(e, &f_split, &km, &kb);
  EXPECT_LT((f_split - f_whole).cwiseAbs().maxCoeff(), 1e-12 * f_whole.cwiseAbs().maxCoeff());
  EXPECT_LT((km + kb - k_whole).cwiseAbs().maxCoeff(), 1e-12 * k_whole.cwiseAbs().maxCoeff());
  // The bending part is the small one (h^2 / l^2 ~ 1e-5 against the membrane's), but not zero.
  EXPECT_GT(kb.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(kb.cwiseAbs().maxCoeff(), 1e-2 * km.cwiseAbs().maxCoeff());
}

TEST(PlateModel, ResidualInertiaIsTheMassMatrixTimesTheAcceleration) {
  // Without a tip body the residual is linear in a with the assembled mass matrix:
  // r(q, 0, a) - r(q, 0, 0) = M a, to round-off of |M a| at the flat state (no elastic forces to
  // cancel: at a strained one they are 1e6 times larger).
  PlateSpec s = paper_plate(3, 2);
  s.tip_body.reset();
  const PlateModel model(s);
  const Eigen::VectorXd q = model.reference_configuration(), zero = Eigen::VectorXd::Zero(model.num_dofs());
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(model.num_dofs(), -3.0, 5.0).array().cos();
  Eigen::VectorXd r1, r0;
  model.residual<double>(q, zero, a, model.nominal_parameters(), &r1);
  model.residual<double>(q, zero, zero, model.nominal_parameters(), &r0);
  const Eigen::VectorXd ma = model.plate_mass_matrix() * a;
  EXPECT_LT((r1 - r0 - ma).cwiseAbs().maxCoeff(), 1e-9 * ma.cwiseAbs().maxCoeff());
}

TEST(PlateModel, ResidualWithTangentsIsTheResidualAndLeavesTheExactMatrix) {
  // The one-pass residual + element tangents against the separate residual and iteration matrix,
  // with Rayleigh beta (its K v term needs the exact tangent) at a moving, deformed state: equal to
  // round-off; and the matrix formed at a different q does not use the left tangents.
  const PlateModel model(paper_plate(3, 2));
  Parameters<double> p = model.nominal_parameters();
  p.alpha_per_s = 0.05;
  p.beta_s = 1e-4;
  const Eigen::VectorXd q = deformed(model, 0.02);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(model.num_dofs(), -0.1, 0.1);
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(model.num_dofs(), 2.0, -1.0);
  Eigen::VectorXd r_plain, r_fused;
  model.residual<double>(q, v, a, p, &r_plain);
  PlateTangentCache cache;
  cache.max_age = 20;
  for (int pass = 0; pass < 2; ++pass) {  // pass 1: the bending tangents are reused (from this q)
    model.residual_with_tangents(q, v, a, p, &cache, &r_fused);
    EXPECT_LT((r_fused - r_plain).cwiseAbs().maxCoeff(), 1e-13 * r_plain.cwiseAbs().maxCoeff());
    PlateModel::Matrix exact = model.make_matrix(), fused = model.make_matrix();
    model.iteration_matrix(q, 1.0, 5e-4, 2.6e-7, p, 1.0, &exact);
    model.iteration_matrix(q, 1.0, 5e-4, 2.6e-7, p, 1.0, &cache, &fused);
    EXPECT_LT((Eigen::MatrixXd(exact) - Eigen::MatrixXd(fused)).cwiseAbs().maxCoeff(),
              1e-13 * Eigen::MatrixXd(exact).cwiseAbs().maxCoeff());
    EXPECT_EQ(cache.age, pass + 1);
    EXPECT_FALSE(cache.membrane_valid);  // consumed
  }
  model.residual_with_tangents(q, v, a, p, &cache, &r_fused);
  const Eigen::VectorXd q2 = deformed(model, 0.03);
  PlateModel::Matrix exact = model.make_matrix(), other = model.make_matrix();
  cache.invalidate();
  model.iteration_matrix(q2, 1.0, 5e-4, 2.6e-7, p, 1.0, &exact);
  model.iteration_matrix(q2, 1.0, 5e-4, 2.6e-7, p, 1.0, &cache, &other);
  EXPECT_EQ((Eigen::MatrixXd(exact) - Eigen::MatrixXd(other)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(PlateModel, CheckStateRejectsLargeMembraneStrainsAndNaN) {
  // The free nodes moved out along x by 10 % (1 %) of their distance from the clamp, slopes r_1 =
  // 1.1 e_x (1.01 e_x): eps_11 is about 0.1 (0.01), and not uniform (the clamped nodes stay).
  // The largest strain must equal the one from the element's generic sample path (combine(), the
  // T-templated code, not the stacked products check_state uses), and 0.05 separates the two.
  const PlateModel model(paper_plate(2, 1));
  EXPECT_EQ(model.check_state(model.reference_configuration()), "");
  auto stretched = [&](double f) {
    Eigen::VectorXd q = model.reference_configuration();
    for (int i = 1; i <= 2; ++i)
      for (int j = 0; j <= 1; ++j) {
        q[model.node_dof(i, j)] *= f;
        q[model.node_dof(i, j) + 3] = f;
      }
    return q;
  };
  for (double f : {1.1, 1.01}) {
    const Eigen::VectorXd q = stretched(f);
    double ref = 0.0;
    for (int k = 0; k < model.num_elements(); ++k)
      ref = std::max(ref, model.element().membrane_samples<double>(model.element_coordinates<double>(q, k)).cwiseAbs().maxCoeff());
    EXPECT_NEAR(model.max_abs_membrane_strain(q), ref, 1e-14);
    EXPECT_NEAR(ref, f - 1.0, 0.5 * (f - 1.0));
  }
  EXPECT_EQ(model.check_state(stretched(1.01)), "");
  EXPECT_NE(model.check_state(stretched(1.1)).find("membrane strain"), std::string::npos);
  Eigen::VectorXd bad = model.reference_configuration();
  bad[5] = std::nan("");
  EXPECT_NE(model.check_state(bad).find("not finite"), std::string::npos);
}

TEST(PlateModel, ReusedBendingTangentChangesOnlyTheNewtonMatrix) {
  // (1) max_age 0 gives exactly the matrix without a cache. (2) A cache from another state gives a
  // different matrix, close to the exact one (the bending part is small). (3) Dynamics: the paper's
  // plate released from a tip force, 0.5 s, with the bending tangents always fresh and reused for
  // 20 matrices: the marker paths agree to 1e-7 m (Newton stops at 1e-8 of the unit-aware norm,
  // 4e-9 m a step; what is left accumulates over the 500 steps to well below this).
  const PlateModel model(paper_plate(4, 2));
  const Parameters<double> p = model.nominal_parameters();
  const Eigen::VectorXd q1 = deformed(model, 0.01), q2 = deformed(model, 0.03);
  PlateModel::Matrix exact = model.make_matrix(), cached = model.make_matrix();
  model.iteration_matrix(q2, 1.0, 0.0, 2.6e-7, p, 1.0, &exact);
  PlateTangentCache cache;
  model.iteration_matrix(q2, 1.0, 0.0, 2.6e-7, p, 1.0, &cache, &cached);
  EXPECT_EQ((Eigen::MatrixXd(exact) - Eigen::MatrixXd(cached)).cwiseAbs().maxCoeff(), 0.0);
  cache.max_age = 5;
  cache.invalidate();
  model.iteration_matrix(q1, 1.0, 0.0, 2.6e-7, p, 1.0, &cache, &cached);  // fills the cache at q1
  model.iteration_matrix(q2, 1.0, 0.0, 2.6e-7, p, 1.0, &cache, &cached);  // reuses it at q2
  EXPECT_EQ(cache.age, 2);
  const double diff = (Eigen::MatrixXd(exact) - Eigen::MatrixXd(cached)).cwiseAbs().maxCoeff();
  EXPECT_GT(diff, 0.0);
  EXPECT_LT(diff, 1e-3 * Eigen::MatrixXd(exact).cwiseAbs().maxCoeff());

  PlateLoad load;
  load.force = model.point_force(0.02, Eigen::Vector3d(0.0, -1.0, 0.2));
  State<double> s0;
  s0.q = solve_static<PlateModel, double>(model, p, load, model.reference_configuration());
  s0.v = Eigen::VectorXd::Zero(model.num_dofs());
  auto run = [&](int reuse) {
    IntegratorOptions opt;
    opt.step_s = 1e-3;
    opt.refactor_every_step = true;
    opt.tangent_reuse_steps = reuse;
    GeneralizedAlpha<PlateModel, double> ga(model, p, opt);
    ga.initialize(s0);
    const double duration = std::getenv("FLEXID_SANITIZED") ? 0.1 : 0.5;
    std::vector<Eigen::Vector3d> path;
    ga.run_until(duration, [&](const State<double>& s, const Eigen::VectorXd&) {
      path.push_back(model.marker_position<double>(s.q));
    });
    return path;
  };
  const auto fresh = run(0), reused = run(20);
  ASSERT_EQ(fresh.size(), reused.size());
  double worst = 0.0, motion = 0.0;
  for (size_t i = 0; i < fresh.size(); ++i) {
    worst = std::max(worst, (fresh[i] - reused[i]).cwiseAbs().maxCoeff());
    motion = std::max(motion, (fresh[i] - fresh[0]).cwiseAbs().maxCoeff());
  }
  std::printf("reused bending tangent: largest difference %.3e m in a motion of %.3e m\n", worst, motion);
  EXPECT_GT(motion, 1e-3);
  EXPECT_LT(worst, 1e-7);
}

}  // namespace
}  // namespace flexid::ancf
