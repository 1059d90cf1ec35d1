// The plate model against references that are not this code: Kirchhoff plate frequencies (Ritz),
// the Euler-Bernoulli beam, the large-deflection benchmarks of Sze, Liu & Lo (2004), the closed-form
// roll-up of a strip under an end moment; and the model's own consistency (tangents, energy).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Geometry>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "flexid/ancf/generalized_alpha.h"
#include "flexid/ancf/experiments.h"
#include "flexid/ancf/simulate.h"
#include "flexid/ancf/modal.h"
#include "flexid/ancf/plate_model.h"
#include "flexid/ancf/statics.h"

namespace flexid::ancf {
namespace {

bool sanitized() { return std::getenv("FLEXID_SANITIZED") != nullptr; }

PlateSpec steel_plate(double a, double b, int nx, int ny, double nu = 0.3) {
  PlateSpec s;
  s.length_m = a;
  s.width_m = b;
  s.thickness_m = 0.4e-3;
  s.density_kg_m3 = 7850;
  s.material = PlateMaterial::isotropic(2e11, nu);
  s.elements_x = nx;
  s.elements_y = ny;
  s.gravity_m_s2.setZero();
  return s;
}

// lambda = omega a^2 sqrt(rho h / D) of the first `count` modes of the flat plate.
std::vector<double> lambdas(const PlateSpec& s, int count) {
  const PlateModel model(s);
  const auto modes = linearized_modes(model, model.reference_configuration(), model.nominal_parameters(), count);
  const double nu = s.material.nu12;
  const double D = s.material.E11_pa * std::pow(s.thickness_m, 3) / (12 * (1 - nu * nu));
  std::vector<double> out;
  for (const Mode& m : modes)
    out.push_back(m.omega_rad_s * s.length_m * s.length_m * std::sqrt(s.density_kg_m3 * s.thickness_m / D));
  return out;
}

TEST(PlateModel, CantileverPlateFrequenciesMatchRitzValues) {
  // Converged Ritz values for the CFFF Kirchhoff plate, nu = 0.3 (references). The
  // conforming bicubic element converges from above; the first three within 1 % on the 8 x 4 mesh
  // (4 x 2 for the first two), the next two within 3 %.
  struct Case {
    double a, b;
    int nx, ny;
    std::vector<double> ref;
    std::vector<double> tol;
  };
  const std::vector<Case> cases = {
      {0.4, 0.204, 4, 2, {3.4403, 14.555, 21.437, 47.476, 60.138}, {0.01, 0.01, 0.03, 0.10, 0.10}},
      {0.4, 0.204, 8, 4, {3.4403, 14.555, 21.437, 47.476, 60.138}, {0.01, 0.01, 0.01, 0.03, 0.03}},
      {0.3, 0.3, 6, 6, {3.4710, 8.5065, 21.285, 27.199, 30.956}, {0.01, 0.01, 0.01, 0.03, 0.03}},
  };
  for (const Case& c : cases) {
    if (sanitized() && c.nx > 4) continue;
    const std::vector<double> l = lambdas(steel_plate(c.a, c.b, c.nx, c.ny), 5);
    for (int i = 0; i < 5; ++i) {
      std::printf("a/b %.3f mesh %dx%d mode %d: lambda %.4f ref %.4f (%+.2f %%)\n", c.a / c.b, c.nx, c.ny, i + 1, l[i],
                  c.ref[i], 100 * (l[i] / c.ref[i] - 1));
      EXPECT_NEAR(l[i], c.ref[i], c.tol[i] * c.ref[i]) << "mesh " << c.nx << "x" << c.ny << " mode " << i + 1;
      EXPECT_GT(l[i], c.ref[i] * (1 - 1e-3)) << "a conforming mesh bounds from above";
    }
  }
}

TEST(PlateModel, NarrowStripMatchesTheBeam) {
  // nu = 0: the strip's plate equations are the Euler-Bernoulli beam's exactly (no anticlastic
  // coupling), so lambda = (beta L)^2 = 3.5160, 22.0345; the 8 x 1 mesh is within 0.1 %.
  const std::vector<double> l = lambdas(steel_plate(0.4, 0.02, 8, 1, 0.0), 2);
  std::printf("strip: %.5f %.5f\n", l[0], l[1]);
  EXPECT_NEAR(l[0], 3.5160, 1e-3 * 3.5160);
  EXPECT_NEAR(l[1], 22.0345, 1e-3 * 22.0345);
}

// The cantilever strip of Sze, Liu & Lo (2004): E = 1.2e6, nu = 0, L = 10, b = 1, h = 0.1.
PlateSpec sze_strip(double L, int nx, const PlateIntegration& integ = {}) {
  PlateSpec s;
  s.length_m = L;
  s.width_m = 1.0;
  s.thickness_m = 0.1;
  s.density_kg_m3 = 1.0;  // L / h = 100: the spec's thin-plate check allows h < L / 10 and b / 10
  s.material = PlateMaterial::isotropic(1.2e6, 0.0);
  s.elements_x = nx;
  s.elements_y = 1;
  s.gravity_m_s2.setZero();
  s.integration = integ;
  return s;
}

TEST(PlateModel, SzeStripUnderEndShear) {
  // Section 3.1: the total end shear P along +y (out of the plate), P_max = 4. References (-u, w):
  // (1.604, 4.933) at P = 2 and (3.286, 6.698) at P = 4; within 1 % on 16 x 1 with 2 x 2 membrane
  // points. Full (4 x 4) membrane integration locks: the table shows how much stiffer it is.
  for (int full : {0, 1}) {
    if (full && sanitized()) continue;
    const PlateModel model(sze_strip(10.0, 16, full ? PlateIntegration::full() : PlateIntegration{}));
    const int tip = model.node_dof(16, 0);
    for (double P : {2.0, 4.0}) {
      PlateLoad load;
      load.force = model.edge_force({0, P, 0});
      StaticOptions opt;
      opt.initial_load_steps = 8;
      const Eigen::VectorXd q =
          solve_static<PlateModel, double>(model, model.nominal_parameters(), load, model.reference_configuration(), opt);
      const double mu = -(q[tip] - 10.0), w = q[tip + 1];
      std::printf("Sze shear, %s integration, P = %.0f: -u = %.4f, w = %.4f\n", full ? "full" : "default", P, mu, w);
      if (!full) {
        EXPECT_NEAR(mu, P == 2.0 ? 1.604 : 3.286, 0.01 * (P == 2.0 ? 1.604 : 3.286));
        EXPECT_NEAR(w, P == 2.0 ? 4.933 : 6.698, 0.01 * (P == 2.0 ? 4.933 : 6.698));
      }
    }
  }
}

TEST(PlateModel, SzeStripUnderEndMomentRollsIntoACircle) {
  // Section 3.2: L = 12, EI = E b h^3 / 12 = 100, the end moment M bends the strip into an arc of
  // radius R = EI / M: tip at (R sin(L/R), R (1 - cos(L/R))). M_max = 2 pi EI / L closes the circle.
  // Newton with the moment's own stiffness (add_load_stiffness), 16 load steps. 16 x 1 elements
  // interpolate the arc to (l/R)^4-ish: within 0.2 % of L up to the half circle, 1 % for the full one.
  const PlateModel model(sze_strip(12.0, 16));
  const double EI = 100.0, L = 12.0, Mmax = 2 * M_PI * EI / L;
  const int tip = model.node_dof(16, 0);
  const Parameters<double> p = model.nominal_parameters();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_dofs());
  for (double frac : {0.25, 0.5, 1.0}) {
    if (sanitized() && frac != 0.5) continue;
    PlateLoad load;
    load.edge_moment_nm = frac * Mmax;
    Eigen::VectorXd q = model.reference_configuration(), r;
    PlateModel::Matrix S = model.make_matrix();
    PlateSolver solver;
    const int steps = 16;
    for (int k = 1; k <= steps; ++k) {
      const double lambda = static_cast<double>(k) / steps;
      for (int it = 0; it < 30; ++it) {
        model.residual<double>(q, zero, zero, p, lambda, load, &r);
        model.iteration_matrix(q, 0.0, 0.0, 1.0, p, lambda, &S);
        model.add_load_stiffness(q, load, lambda, &S);
        ASSERT_TRUE(solver.factorize(S));
        solver.solve_in_place(r);
        q -= r;
        if (r.cwiseAbs().maxCoeff() < 1e-12) break;
      }
    }
    const double R = EI / load.edge_moment_nm;
    const double x = R * std::sin(L / R), y = R * (1 - std::cos(L / R));
    std::printf("end moment %.2f Mmax: tip (%.5f, %.5f) closed form (%.5f, %.5f)\n", frac, q[tip], q[tip + 1], x, y);
    const double tol = (frac < 0.75 ? 0.002 : 0.01) * L;
    EXPECT_NEAR(q[tip], x, tol);
    EXPECT_NEAR(q[tip + 1], y, tol);
    // The node at the edge z = -b/2: nu = 0, so the width should not change; the assumed membrane
    // strains let it move by 0.14 % of b at the full roll-up.
    EXPECT_NEAR(q[tip + 2], -0.5, 2e-3);
  }
}

PlateSpec paper_plate(int nx = 4, int ny = 2, bool gravity = true) {
  PlateSpec s = steel_plate(0.4, 0.204, nx, ny);
  s.tip_body = PlateTipBodySpec{0.4, 0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()};
  if (gravity) s.gravity_m_s2 = Eigen::Vector3d(0, -9.81, 0);
  return s;
}

TEST(PlateTipBody, InertiaForcesFollowLagrangesEquations) {
  // A body with an offset centre of mass and a full inertia tensor on a slightly strained frame:
  // Q_in must equal d/dt(dT/dy') - dT/dy with T = 1/2 y'^T M(y) y' (central differences in y).
  Eigen::Matrix3d J;
  J << 2e-4, 1e-5, -2e-5, 1e-5, 3e-4, 3e-5, -2e-5, 3e-5, 4e-4;
  const PlateTipBody body(0.4, Eigen::Vector3d(0.01, -0.02, 0.03), J);
  Vector9<double> y, v, a;
  y << 0.4, -0.05, 0.01, 0.98, -0.2, 0.01, 0.02, 0.05, 1.001;
  v << 0.1, -0.3, 0.2, 0.5, 0.7, -0.4, -0.6, 0.2, 0.3;
  a << 1.0, -2.0, 0.5, 3.0, -1.0, 2.0, 0.7, -0.4, 1.5;
  const Vector9<double> Q = body.inertia_forces<double>(y, v, a, 1.0);
  const double h = 1e-6;
  const Eigen::Matrix<double, 9, 9> dM = (body.mass_matrix(y + h * v) - body.mass_matrix(y - h * v)) / (2 * h);
  Vector9<double> ref = body.mass_matrix(y) * a + dM * v;
  for (int k = 0; k < 9; ++k) {
    Vector9<double> yp = y, ym = y;
    yp[k] += h;
    ym[k] -= h;
    ref[k] -= (body.kinetic_energy(yp, v) - body.kinetic_energy(ym, v)) / (2 * h);
  }
  // Truncation h^2 and round-off 1e-16 / h: 1e-7 of the forces' size.
  EXPECT_LT((Q - ref).cwiseAbs().maxCoeff(), 1e-7 * Q.cwiseAbs().maxCoeff());
  // On an orthonormal frame turning at omega: T = m/2 |v_c|^2 + 1/2 omega^T J omega (rigid body).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d w(0.3, -1.1, 0.8), vr(0.2, 0.1, -0.4), c(0.01, -0.02, 0.03);
  // Body axes (t, w, n) = (R e1, R e2, R e2 x R e1 = -R e3): the third axis is -R e3.
  Eigen::Matrix3d Rb;
  Rb << R.col(0), R.col(1), -R.col(2);
  Vector9<double> yr, vy;
  yr << 0.1, 0.2, 0.3, R.col(0), R.col(1);
  vy << vr, w.cross(R.col(0)), w.cross(R.col(1));
  const Eigen::Vector3d vc = vr + w.cross(Rb * c);
  const Eigen::Vector3d wb = Rb.transpose() * w;  // omega in body axes
  const double Tref = 0.5 * 0.4 * vc.squaredNorm() + 0.5 * wb.dot(J * wb);
  EXPECT_NEAR(body.kinetic_energy(yr, vy), Tref, 1e-12 * Tref);
}

TEST(PlateModel, IterationMatrixIsTheResidualsJacobian) {
  // At rest (v = a = 0) the residual is s Q^e(q) - lambda (Q^g + Q^g_tip(q)), whose Jacobian the
  // iteration matrix with c_k = 1 must be (the tip body with an offset centre of mass, gravity sideways
  // too), against central differences in every coordinate of a deformed state.
  PlateSpec s = paper_plate(2, 2);
  s.tip_body->attachment_m = 0.03;
  s.tip_body->com_offset_m = Eigen::Vector3d(0.01, 0.02, -0.01);
  s.gravity_m_s2 = Eigen::Vector3d(1.0, -9.81, 2.0);
  const PlateModel model(s);
  Eigen::VectorXd q = model.reference_configuration();
  for (int i = 0; i < q.size(); ++i) q[i] += 0.01 * std::sin(1.3 * i) * model.coordinate_scale()[i];
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
  Parameters<double> p = model.nominal_parameters();
  p.stiffness_factor = 1.3;
  PlateModel::Matrix S = model.make_matrix();
  model.iteration_matrix(q, 0.0, 0.0, 1.0, p, 1.0, &S);
  const Eigen::MatrixXd K(S);
  double worst = 0.0;
  for (int j = 0; j < q.size(); ++j) {
    const double h = 1e-7 * model.coordinate_scale()[j];
    Eigen::VectorXd qp = q, qm = q, rp, rm;
    qp[j] += h;
    qm[j] -= h;
    model.residual<double>(qp, zero, zero, p, &rp);
    model.residual<double>(qm, zero, zero, p, &rm);
    worst = std::max(worst, ((rp - rm) / (2 * h) - K.col(j)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6 * K.cwiseAbs().maxCoeff());
  EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-9 * K.cwiseAbs().maxCoeff());
}

TEST(PlateModel, PaperPlateFrequencies) {
  // The paper's plate (400 x 204 x 0.4 mm steel, E = 200 GPa, 400 g at the free edge's centre).
  // Bare: f1 = 3.4403 / a^2 sqrt(D / rho h) / 2 pi = 2.090 Hz (Ritz). With the 400 g and no gravity,
  // a Rayleigh estimate with the static deflection shape gives 0.78 Hz; sagging under gravity about
  // 1.1 Hz is expected (the paper measured about 1.2 Hz). Tolerances: 1 %, 5 %, 15 %.
  const double D = 2e11 * std::pow(0.4e-3, 3) / (12 * 0.91);
  const double f_bare = 3.4403 / 0.16 * std::sqrt(D / (7850 * 0.4e-3)) / (2 * M_PI);
  PlateSpec bare = paper_plate(4, 2, false);
  bare.tip_body.reset();
  const PlateModel mb(bare);
  const double f0 = linearized_modes(mb, mb.reference_configuration(), mb.nominal_parameters(), 1)[0].f_hz;
  const PlateModel mt(paper_plate(4, 2, false));
  const double f1 = linearized_modes(mt, mt.reference_configuration(), mt.nominal_parameters(), 1)[0].f_hz;
  const PlateModel mg(paper_plate(4, 2, true));
  const Eigen::VectorXd qs =
      solve_static<PlateModel, double>(mg, mg.nominal_parameters(), PlateLoad{}, mg.reference_configuration());
  const auto modes = linearized_modes(mg, qs, mg.nominal_parameters(), 3);
  const Eigen::Vector3d tip = mg.marker_position<double>(qs);
  std::printf("paper plate: bare f1 %.4f Hz (Ritz %.4f), 400 g no gravity %.4f Hz, sagging %.4f Hz (f2 %.3f, f3 %.3f)"
              ", sag tip (%.4f, %.4f, %.4f) m\n",
              f0, f_bare, f1, modes[0].f_hz, modes[1].f_hz, modes[2].f_hz, tip.x(), tip.y(), tip.z());
  EXPECT_NEAR(f0, f_bare, 0.01 * f_bare);
  EXPECT_NEAR(f1, 0.78, 0.05 * 0.78);
  EXPECT_NEAR(modes[0].f_hz, 1.1, 0.15 * 1.1);
  EXPECT_NEAR(tip.z(), 0.0, 1e-9);
}

TEST(PlateModel, UndampedMotionKeepsItsEnergy) {
  // Released from the equilibrium under gravity and a tip force (0, -1, 0.3) N, no damping,
  // generalized-alpha with rho_inf = 1 (no numerical dissipation): the total energy must stay within
  // 1 % of the energy released (the trapezoidal rule conserves it up to O(h^2) oscillations).
  const PlateModel model(paper_plate(4, 2, true));
  const Parameters<double> p = model.nominal_parameters();
  PlateLoad load;
  load.force = model.point_force(0.0, Eigen::Vector3d(0.0, -1.0, 0.3));
  State<double> s0;
  s0.q = solve_static<PlateModel, double>(model, p, load, model.reference_configuration());
  s0.v = Eigen::VectorXd::Zero(model.num_dofs());
  const Eigen::VectorXd qeq = solve_static<PlateModel, double>(model, p, PlateLoad{}, model.reference_configuration());
  IntegratorOptions opt;
  opt.step_s = 1e-3;
  opt.spectral_radius = 1.0;
  opt.refactor_every_step = true;
  GeneralizedAlpha<PlateModel, double> ga(model, p, opt);
  ga.initialize(s0);
  const double E0 = model.potential_energy(s0.q), released = E0 - model.potential_energy(qeq);
  double worst = 0.0;
  const double duration = sanitized() ? 0.1 : 1.5;
  ga.run_until(duration, [&](const State<double>& s, const Eigen::VectorXd&) {
    worst = std::max(worst, std::abs(model.kinetic_energy(s.q, s.v) + model.potential_energy(s.q) - E0));
  });
  std::printf("energy: released %.4e J, largest drift %.3e J (%s)\n", released, worst, ga.summary().brief_report().c_str());
  EXPECT_GT(released, 0.0);
  EXPECT_LT(worst, 0.01 * released);
}

TEST(PlateModel, AssumedMembraneStrainsRemoveLocking) {
  // The paper's plate (h = 0.4 mm, elements 100 mm long: l / h = 250) sagging under gravity and
  // 400 g: slopes of order 1, so the bicubic arc has spurious membrane strains. Reference: the 8 x 4
  // mesh with the default (assumed-strain) membrane. The default 4 x 2 mesh is within 1 % of it in
  // sag and f1; full 4 x 4 membrane integration locks the 4 x 2 mesh (stiffer: smaller sag).
  struct Run {
    double sag, f1;
  };
  auto run = [](int nx, int ny, const PlateIntegration& integ) {
    PlateSpec s = paper_plate(nx, ny, true);
    s.integration = integ;
    const PlateModel m(s);
    const Eigen::VectorXd q =
        solve_static<PlateModel, double>(m, m.nominal_parameters(), PlateLoad{}, m.reference_configuration());
    return Run{-m.marker_position<double>(q).y(), linearized_modes(m, q, m.nominal_parameters(), 1)[0].f_hz};
  };
  const Run ref = run(8, 4, PlateIntegration{});
  const Run def = run(4, 2, PlateIntegration{});
  const Run full = run(4, 2, PlateIntegration::full());
  const Run full8 = run(8, 4, PlateIntegration::full());
  std::printf("locking: sag / f1  8x4 default %.5f m %.4f Hz | 4x2 default %.5f m %.4f Hz | 4x2 full %.5f m %.4f Hz"
              " | 8x4 full %.5f m %.4f Hz\n",
              ref.sag, ref.f1, def.sag, def.f1, full.sag, full.f1, full8.sag, full8.f1);
  EXPECT_NEAR(def.sag, ref.sag, 0.01 * ref.sag);
  EXPECT_NEAR(def.f1, ref.f1, 0.01 * ref.f1);
  EXPECT_LT(full.sag, def.sag);  // locking only stiffens
}

TEST(PlateModel, JetDerivativesOfTheMotionMatchFiniteDifferences) {
  // What a fit of E and alpha to a 3D track needs: the marker path in ceres::Jet, its derivatives
  // with respect to the stiffness factor and alpha against central differences of double runs
  // (h = 1e-4: truncation ~1e-8 relative, the solutions' round-off ~1e-10 m / h -> 1e-4 is safe).
  // With the values from a double run on a second thread (derivative_thread, which hands its Newton
  // factorisations over with the steps), the marker's values are the double run's to round-off and
  // the derivative parts the serial run's within Newton's tolerance (the same iterations with
  // matrices equal to round-off: the serial run's values differ from the double run's by ~1e-15 m;
  // measured 6e-10 of 1e-3 + the part, bound 1e-8).
  using J = ceres::Jet<double, 2>;
  const PlateModel model(paper_plate(2, 1, true));
  PlateExperiment ex;
  ex.structure = model.spec();
  ex.initial.shape = InitialShape::kStaticTipForce;
  ex.initial.tip_force_n = Eigen::Vector3d(0.0, -0.5, 0.05);
  ex.simulation.duration_s = sanitized() ? 0.01 : 0.1;
  Parameters<J> pj;
  pj.stiffness_factor = J(1.0, 0);
  pj.alpha_per_s = J(0.5, 1);
  IntegratorSummary serial, threaded;
  const MarkerPath<J, 3> path = simulate_marker(model, ex, pj, &serial);
  ex.simulation.integrator.derivative_thread = true;
  const MarkerPath<J, 3> followed = simulate_marker(model, ex, pj, &threaded);
  ex.simulation.integrator.derivative_thread = false;
  Parameters<double> pd;
  pd.alpha_per_s = 0.5;
  const MarkerPath<double, 3> values = simulate_marker(model, ex, pd);
  ASSERT_EQ(followed.size(), path.size());
  ASSERT_EQ(values.size(), path.size());
  // The same matrices to round-off, so the same iterations (equal here; 1 % allows a step whose
  // last correction lands at the tolerance on one side and not the other).
  EXPECT_NEAR(threaded.jet_residual_evaluations, serial.jet_residual_evaluations,
              0.01 * serial.jet_residual_evaluations);
  double worst = 0.0;
  for (size_t i = 0; i < path.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      ASSERT_NEAR(followed.position_m[i][c].a, values.position_m[i][c], 1e-14) << "t = " << path.t_s[i];
      ASSERT_NEAR(path.position_m[i][c].a, values.position_m[i][c], 1e-14) << "t = " << path.t_s[i];
      for (int k = 0; k < 2; ++k) {
        const double d = std::abs(followed.position_m[i][c].v[k] - path.position_m[i][c].v[k]);
        worst = std::max(worst, d / (1e-3 + std::abs(path.position_m[i][c].v[k])));
        ASSERT_LT(d, 1e-8 * (1e-3 + std::abs(path.position_m[i][c].v[k])))
            << "t = " << path.t_s[i] << ", coordinate " << c << ", part " << k;
      }
    }
  std::printf("derivative thread: largest relative difference of the derivative parts %.3g\n", worst);
  const Vec3<J> end = path.position_m.back();
  for (int k = 0; k < 2; ++k) {
    const double h = 1e-4;
    Parameters<double> pp, pm;
    pp.alpha_per_s = pm.alpha_per_s = 0.5;
    (k == 0 ? pp.stiffness_factor : pp.alpha_per_s) += h;
    (k == 0 ? pm.stiffness_factor : pm.alpha_per_s) -= h;
    const Eigen::Vector3d yp = simulate_marker(model, ex, pp).position_m.back();
    const Eigen::Vector3d ym = simulate_marker(model, ex, pm).position_m.back();
    const Eigen::Vector3d fd = (yp - ym) / (2 * h);
    for (int c = 0; c < 2; ++c) {
      std::printf("d marker[%d] / d p%d: jet %.6e fd %.6e\n", c, k, end[c].v[k], fd[c]);
      EXPECT_NEAR(end[c].v[k], fd[c], 1e-4 * fd.cwiseAbs().maxCoeff() + 1e-12);
    }
  }
}

}  // namespace
}  // namespace flexid::ancf
