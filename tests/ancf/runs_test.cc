// Whole runs: the derivatives of a simulation on ceres::Jet against central differences of double
// runs (what the fit relies on), failure detection (SimulationError, never NaN), the initial shapes.
#include <cmath>
#include <cstdio>
#include <string>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "flexid/ancf/generalized_alpha.h"
#include "paper_case.h"

namespace flexid::ancf {
namespace {

using testing::index_at;
using testing::paper_beam;
using testing::paper_release;
using Jet2 = ceres::Jet<double, 2>;

// The tip's position at the end of a run, as a function of (stiffness_factor, alpha).
template <typename T>
Vector2<T> tip_at_end(const BeamExperiment& ex, const T& stiffness, const T& alpha) {
  const CantileverModel model(ex.structure);
  Parameters<T> p;
  p.stiffness_factor = stiffness;
  p.alpha_per_s = alpha;
  return simulate_marker(model, ex, p).position_m.back();
}

// d(tip)/d(stiffness_factor, alpha) of 0.3 s runs, from the straight release and from a static
// equilibrium under a tip force (whose derivatives come from solve_static in T). Newton tolerance
// 1e-12 for both; central differences with steps 1e-4 (truncation ~1e-8 relative, Newton noise
// ~1e-12 * L / 1e-4 ~ 4e-9 m): agreement within 1e-5 relative to the largest derivative.
TEST(Runs, JetDerivativesOfAWholeRunMatchCentralDifferences) {
  for (InitialShape shape : {InitialShape::kStraight, InitialShape::kStaticTipForce}) {
    BeamExperiment ex = paper_release(0.3);
    ex.initial.shape = shape;
    ex.initial.tip_force_n = Eigen::Vector2d(0.0, -0.05);
    ex.simulation.integrator.tolerance = 1e-12;
    ex.simulation.statics.tolerance = 1e-13;
    const double s0 = 1.0, a0 = 0.3, h = 1e-4;
    const Vector2<Jet2> tj = tip_at_end<Jet2>(ex, Jet2(s0, 0), Jet2(a0, 1));
    const Eigen::Vector2d ds = (tip_at_end<double>(ex, s0 + h, a0) - tip_at_end<double>(ex, s0 - h, a0)) / (2 * h);
    const Eigen::Vector2d da = (tip_at_end<double>(ex, s0, a0 + h) - tip_at_end<double>(ex, s0, a0 - h)) / (2 * h);
    const double scale = std::max(ds.cwiseAbs().maxCoeff(), da.cwiseAbs().maxCoeff());
    const Eigen::Vector2d t0 = tip_at_end<double>(ex, s0, a0);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(tj[k].a, t0[k], 1e-9) << "value, coordinate " << k;
      EXPECT_NEAR(tj[k].v[0], ds[k], 1e-5 * scale) << "d/d stiffness, coordinate " << k;
      EXPECT_NEAR(tj[k].v[1], da[k], 1e-5 * scale) << "d/d alpha, coordinate " << k;
    }
    EXPECT_GT(ds.cwiseAbs().maxCoeff(), 1e-3);  // the derivatives are not trivially zero
    EXPECT_GT(da.cwiseAbs().maxCoeff(), 1e-4);
  }
}

// Newton iterates on the value parts alone and the derivative parts are solved for afterwards,
// with a matrix whose tip-body part leaves out the velocity-dependent tangents: with a tip body off
// the node (centre of mass 12 mm along, 6 mm across, rotary inertia) and the tip mass factor as a
// third unknown (a parameter inside M(q)), a Jet run's marker is the double run's to round-off (the
// state's values are the double run's) and its derivatives match central differences (tolerances and
// steps as above; 0.5 s) — with beta 0 (the elastic forces' derivative parts from the linearisation)
// and 1e-4 (from Jets), serially and with the values on a second thread (derivative_thread).
TEST(Runs, JetRunTakesTheDoubleRunsValuesAndDerivativesThroughAnOffsetTipBody) {
  using Jet3 = ceres::Jet<double, 3>;
  for (double beta : {0.0, 1e-4}) {
    BeamExperiment ex = paper_release(0.5);
    ex.structure.tip_body = TipBodySpec{0.03, {0.012, 0.006}, 2e-6};
    ex.simulation.integrator.tolerance = 1e-12;
    const CantileverModel model(ex.structure);
    auto tip = [&](auto s, auto a, auto m) {
      using T = decltype(s);
      Parameters<T> p;
      p.stiffness_factor = s;
      p.alpha_per_s = a;
      p.beta_s = T(beta);
      p.tip_mass_factor = m;
      return simulate_marker(model, ex, p).position_m;
    };
    const auto td = tip(1.0, 0.3, 1.0);
    const double h = 1e-4;
    const Eigen::Vector2d d[3] = {(tip(1.0 + h, 0.3, 1.0).back() - tip(1.0 - h, 0.3, 1.0).back()) / (2 * h),
                                  (tip(1.0, 0.3 + h, 1.0).back() - tip(1.0, 0.3 - h, 1.0).back()) / (2 * h),
                                  (tip(1.0, 0.3, 1.0 + h).back() - tip(1.0, 0.3, 1.0 - h).back()) / (2 * h)};
    for (bool thread : {false, true}) {
      SCOPED_TRACE(::testing::Message() << "beta " << beta << ", derivative_thread " << thread);
      ex.simulation.integrator.derivative_thread = thread;
      const auto tj = tip(Jet3(1.0, 0), Jet3(0.3, 1), Jet3(1.0, 2));
      ex.simulation.integrator.derivative_thread = false;
      ASSERT_EQ(tj.size(), td.size());
      double worst = 0.0;
      for (size_t i = 0; i < td.size(); ++i)
        for (int k = 0; k < 2; ++k) worst = std::max(worst, std::abs(tj[i][k].a - td[i][k]));
      std::printf("beta %g, thread %d: largest |Jet value - double| on the marker %.3g m\n", beta, thread, worst);
      EXPECT_LT(worst, 1e-14);  // round-off: Jet divides through reciprocals (measured 1.4e-15 m)
      for (int u = 0; u < 3; ++u) {
        EXPECT_GT(d[u].cwiseAbs().maxCoeff(), 1e-4) << "unknown " << u << ": the derivative is not trivially zero";
        for (int k = 0; k < 2; ++k)
          EXPECT_NEAR(tj.back()[k].v[u], d[u][k], 1e-5 * d[u].cwiseAbs().maxCoeff())
              << "unknown " << u << ", coordinate " << k;
      }
    }
  }
}

// A step that blows up raises SimulationError naming the time, never a NaN path.
TEST(Runs, ADivergingRunRaisesSimulationError) {
  // 1000 m/s on the tip: the tension m v^2 / L would strain the wire by ~30 %, beyond the model.
  BeamExperiment ex = paper_release(0.05);
  ex.initial.shape = InitialShape::kTipVelocity;
  ex.initial.tip_velocity_m_s = Eigen::Vector2d(0, -1000);
  try {
    simulate_marker(ex);
    ADD_FAILURE() << "no SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_TRUE(std::isfinite(e.time_reached()));
    EXPECT_GE(e.time_reached(), 0.0);
    EXPECT_NE(std::string(e.what()).find("simulation failed at t ="), std::string::npos) << e.what();
  }
  // The same failure, the same message and time, where a Jet run takes its values from a double run
  // on a second thread.
  std::string serial;
  try {
    simulate_marker(ex);
  } catch (const SimulationError& e) {
    serial = e.what();
  }
  ex.simulation.integrator.derivative_thread = true;
  const CantileverModel diverging(ex.structure);
  Parameters<ceres::Jet<double, 2>> pj;
  pj.stiffness_factor = ceres::Jet<double, 2>(1.0, 0);
  try {
    simulate_marker(diverging, ex, pj);
    ADD_FAILURE() << "no SimulationError with the derivative thread";
  } catch (const SimulationError& e) {
    EXPECT_EQ(std::string(e.what()), serial);
  }
  ex.simulation.integrator.derivative_thread = false;
  // A NaN parameter is caught at the first force evaluation.
  const CantileverModel model(ex.structure);
  Parameters<double> p;
  p.stiffness_factor = std::nan("");
  GeneralizedAlpha<CantileverModel, double> ga(model, p, ex.simulation.integrator);
  EXPECT_THROW(ga.initialize(initial_state(model, InitialCondition<2>{}, p, ex.simulation)), SimulationError);
  // A NaN appearing mid-run (alpha = NaN multiplies a nonzero velocity only after the first step).
  Parameters<double> pa;
  pa.alpha_per_s = std::nan("");
  EXPECT_THROW(simulate_marker(model, paper_release(0.05), pa), SimulationError);
}

// The paper case with the paper's alpha = 0.02 1/s: at 7.6 s one 1 ms step defeats Newton (full
// Newton diverges from the predictor; before the substep fallback the run ended there with
// SimulationError). The integrator takes that step as substeps and the run completes. With the
// fixed 2, 4, 8 substep fallback the rest of the run was rough (37 substepped steps, 4.2 Newton
// iterations per step); with error control the steps after it stay split into 0.5 ms substeps
// (measured: 2596 steps split, 5192 substeps, 3.5 Newton iterations per step). Bounds: at least
// one split, at most the 3000 steps from 7 s on, no substep below 0.25 ms.
TEST(Runs, PaperCaseWithAlphaRunsTenSeconds) {
  BeamExperiment ex = paper_release(10.0);
  ex.structure.damping.alpha_per_s = 0.02;
  IntegratorSummary summary;
  const MarkerPath<double, 2> p = simulate_marker(ex, &summary);
  EXPECT_EQ(summary.steps, 10000);
  EXPECT_GE(summary.substepped_steps, 1);
  EXPECT_LE(summary.substepped_steps, 3000);
  EXPECT_GE(summary.smallest_step_s, 2.5e-4);
  for (const auto& r : p.position_m) ASSERT_TRUE(r.allFinite());
  // Damped by alpha / 2 = 0.01 1/s: the energy lost over 10 s is small, the motion stays large.
  EXPECT_LT(p.position_m[testing::index_at(p, 9.9)].y(), 0.0);
}

// interface.md's three initial shapes.
TEST(Runs, InitialShapes) {
  BeamExperiment ex = paper_release(0.01);
  const CantileverModel model(ex.structure);
  const Parameters<double> p = model.nominal_parameters();
  // straight: along +x at rest.
  const MarkerPath<double, 2> s = simulate_marker(ex);
  EXPECT_NEAR(s.position_m[0].x(), 0.4, 1e-15);
  EXPECT_NEAR(s.position_m[0].y(), 0.0, 1e-15);
  EXPECT_EQ(s.velocity_m_s[0].norm(), 0.0);
  // static_tip_force: the equilibrium under gravity and the force (static residual ~ 0), at rest;
  // released, the tip accelerates against the removed force.
  InitialCondition<2> f;
  f.shape = InitialShape::kStaticTipForce;
  f.tip_force_n = Eigen::Vector2d(0, -0.05);
  const State<double> sf = initial_state(model, f, p, ex.simulation);
  Eigen::VectorXd r;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_dofs());
  model.residual<double>(sf.q, zero, zero, p, 1.0, f.tip_force_n, &r);
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(sf.v.norm(), 0.0);
  GeneralizedAlpha<CantileverModel, double> ga(model, p, ex.simulation.integrator);
  ga.initialize(sf);
  EXPECT_GT(ga.acceleration()[model.num_dofs() - 3], 0.5 * 0.05 / 0.022);  // ~F / m, upward
  // tip_velocity: the gravity equilibrium set moving by a short impact on the tip (impact_velocity):
  // the tip node moves at the given velocity, the first node (5 cm from the clamp) slower, and the run
  // of 0.5 m/s under gravity goes through 0.2 s (giving the velocity to the tip node alone made Newton
  // fail within 3 steps).
  InitialCondition<2> v;
  v.shape = InitialShape::kTipVelocity;
  v.tip_velocity_m_s = Eigen::Vector2d(0.1, -0.5);
  const State<double> sv = initial_state(model, v, p, ex.simulation);
  const Eigen::VectorXd qg =
      solve_static<CantileverModel, double>(model, p, Eigen::Vector2d::Zero(), model.reference_configuration());
  EXPECT_LT((sv.q - qg).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((model.marker_velocity<double>(sv.q, sv.v) - v.tip_velocity_m_s).norm(), 1e-15);
  const int n = model.num_dofs();
  EXPECT_LT(sv.v.segment<2>(0).norm(), 0.8 * v.tip_velocity_m_s.norm());
  // The sagged start is lower than the force-free one, and the path starts there.
  EXPECT_LT(sf.q[model.num_dofs() - 3], qg[model.num_dofs() - 3]);
  ex.initial = v;
  ex.simulation.duration_s = 0.2;
  const MarkerPath<double, 2> pv = simulate_marker(ex);
  EXPECT_LT((pv.velocity_m_s[0] - v.tip_velocity_m_s).norm(), 1e-12);
  EXPECT_LT(pv.position_m[index_at(pv, 0.005)].y(), qg[n - 3] - 1e-3);  // it moved down, by ~2.5 mm
  for (const auto& r : pv.position_m) ASSERT_TRUE(r.allFinite());
}

}  // namespace
}  // namespace flexid::ancf
