// The ANCF cantilever in motion: energy, damping, convergence orders, Exudyn's release run, the
// initial shapes, failure detection, and the derivatives of a whole run on ceres::Jet.
#include <cmath>
#include <limits>
#include <cstdio>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "flexid/ancf/generalized_alpha.h"
#include "flexid/ancf/modal.h"
#include "paper_case.h"

namespace flexid::ancf {
namespace {

using testing::index_at;
using testing::paper_beam;
using testing::paper_release;
using testing::sanitized;

// (4a) Undamped release of the paper case, 10 s at 1 ms, rho_inf = 0.9: total energy (kinetic +
// elastic + gravity, zero at the straight start) against the energy scale m_tip g |y_sag| ~ 0.05 J.
// Generalized-alpha is not energy conserving: it dissipates the unresolved modes (omega h >> 1) at
// the rate set by rho_inf and the resolved ones at O((omega h)^3). Measured: the energy stays within
// [-1.6e-6, +7e-12] J of the start over 10 s (3e-5 of the scale; a loss, no gain beyond round-off),
// so the bound is E(0) - 1e-5 J <= E(t) <= E(0) + 1e-8 J (2e-4 of the scale; same under 2 s).
TEST(Dynamics, EnergyDriftOfTheUndampedReleaseIsBounded) {
  const BeamExperiment ex = paper_release(sanitized() ? 2.0 : 10.0);
  const CantileverModel model(ex.structure);
  GeneralizedAlpha<CantileverModel, double> ga(model, model.nominal_parameters(), ex.simulation.integrator);
  ga.initialize(initial_state(model, ex.initial, model.nominal_parameters(), ex.simulation));
  const double e0 = model.kinetic_energy(ga.state().q, ga.state().v) + model.potential_energy(ga.state().q);
  double lo = 0, hi = 0, kmax = 0;
  ga.run_until(ex.simulation.duration_s, [&](const State<double>& s, const Eigen::VectorXd&) {
    const double k = model.kinetic_energy(s.q, s.v), e = k + model.potential_energy(s.q) - e0;
    lo = std::min(lo, e), hi = std::max(hi, e), kmax = std::max(kmax, k);
  });
  std::printf("energy drift over %.0f s: [%.3g, %.3g] J, max kinetic %.3g J\n", ex.simulation.duration_s, lo, hi, kmax);
  EXPECT_NEAR(e0, 0.0, 1e-12);
  EXPECT_GT(kmax, 0.03);  // the beam did swing
  EXPECT_GT(lo, -1e-5);
  EXPECT_LT(hi, 1e-8);
}

// (4b) D = alpha M alone: every mode of M q'' + alpha M q' + K q = 0 decays as exp(-alpha t / 2).
// No gravity, the 20 g tip mass given 0.05 m/s, alpha = 0.4 1/s: the peaks of the tip's y over 6 s
// (4 periods of 0.74 Hz) fitted by log-linear least squares give the rate within 1 % of alpha / 2
// (generalized-alpha's own damping at omega h = 0.005 is ~1e-8, the peak sampling error ~1e-4).
TEST(Dynamics, MassProportionalDampingDecaysAtHalfAlpha) {
  BeamExperiment ex;
  ex.structure = paper_beam(8, 0.020, 0.0);
  ex.structure.damping.alpha_per_s = 0.4;
  ex.initial.shape = InitialShape::kTipVelocity;
  ex.initial.tip_velocity_m_s = Eigen::Vector2d(0, 0.05);
  ex.simulation.duration_s = 6.0;
  const CantileverModel model(ex.structure);
  const MarkerPath<double, 2> p = simulate_marker(model, ex, model.nominal_parameters());
  std::vector<double> t, ln;
  for (size_t i = 1; i + 1 < p.t_s.size(); ++i) {
    const double y0 = p.position_m[i - 1].y(), y1 = p.position_m[i].y(), y2 = p.position_m[i + 1].y();
    if (y1 > y0 && y1 >= y2 && y1 > 0) {  // a maximum: refine by the parabola through three samples
      const double d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2);
      t.push_back(p.t_s[i] + d * (p.t_s[i + 1] - p.t_s[i]));
      ln.push_back(std::log(y1 - 0.125 * (y0 - y2) * d));
    }
  }
  ASSERT_GE(t.size(), 4u);
  double st = 0, sl = 0, stt = 0, stl = 0;
  const double n = static_cast<double>(t.size());
  for (size_t i = 0; i < t.size(); ++i) st += t[i], sl += ln[i], stt += t[i] * t[i], stl += t[i] * ln[i];
  const double slope = (n * stl - st * sl) / (n * stt - st * st);
  std::printf("decay rate %.6f 1/s (alpha/2 = 0.2), %zu peaks\n", -slope, t.size());
  EXPECT_NEAR(-slope, 0.2, 0.002);
}

// (5a) Observed orders in the element count: the static sag and the first frequency about it
// against 128 elements. Cubic Hermite elements: order 4 is expected for both in the linear regime;
// measured 3.8-4.0 between 4, 8 and 16 elements (2 elements are pre-asymptotic: 2.7). Bound: >= 3.
TEST(Dynamics, ConvergenceOrderInElements) {
  auto sag = [](int n, double* f1) {
    const CantileverModel model(paper_beam(n));
    const Eigen::VectorXd q = solve_static<CantileverModel, double>(model, model.nominal_parameters(),
                                                                    Eigen::Vector2d::Zero(), model.reference_configuration());
    *f1 = linearized_modes(model, q, model.nominal_parameters(), 1)[0].f_hz;
    return q[4 * n - 3];
  };
  double fref, f2, f4, f8;  // named by halvings: 4, 8, 16 elements
  const double yref = sag(128, &fref), y2 = sag(4, &f2), y4 = sag(8, &f4), y8 = sag(16, &f8);
  const double oy1 = std::log2(std::abs(y2 - yref) / std::abs(y4 - yref));
  const double oy2 = std::log2(std::abs(y4 - yref) / std::abs(y8 - yref));
  const double of1 = std::log2(std::abs(f2 - fref) / std::abs(f4 - fref));
  const double of2 = std::log2(std::abs(f4 - fref) / std::abs(f8 - fref));
  std::printf("sag: y4 %.8f y8 %.8f y16 %.8f ref %.7f orders %.2f %.2f; f1: %.7f %.7f %.7f ref %.7f orders %.2f %.2f\n",
              y2, y4, y8, yref, oy1, oy2, f2, f4, f8, fref, of1, of2);
  EXPECT_GT(oy1, 3.0);
  EXPECT_GT(oy2, 3.0);
  EXPECT_GT(of1, 3.0);
  EXPECT_GT(of2, 3.0);
}

// (5b) Observed order in the time step: the tip's y at 0.5 s of the release with h = 4, 2, 1 ms
// against 0.125 ms. Generalized-alpha is second order: measured ~2. Bound: between 1.7 and 2.5.
// The order of the fixed-step method: error control (which would split the 4 and 2 ms steps) off.
TEST(Dynamics, ConvergenceOrderInTimeStep) {
  auto uy = [](double h) {
    BeamExperiment ex = paper_release(0.5, h);
    ex.simulation.integrator.local_error_tolerance = std::numeric_limits<double>::infinity();
    const MarkerPath<double, 2> p = simulate_marker(ex);
    return p.position_m[index_at(p, 0.5)].y();
  };
  const double ref = uy(0.125e-3), a = uy(4e-3), b = uy(2e-3), c = uy(1e-3);
  const double o1 = std::log2(std::abs(a - ref) / std::abs(b - ref)), o2 = std::log2(std::abs(b - ref) / std::abs(c - ref));
  std::printf("uy(0.5): h=4ms %.7f 2ms %.7f 1ms %.7f 0.125ms %.7f orders %.2f %.2f\n", a, b, c, ref, o1, o2);
  EXPECT_GT(o1, 1.7);
  EXPECT_LT(o1, 2.5);
  EXPECT_GT(o2, 1.7);
  EXPECT_LT(o2, 2.5);
}

// (6b) Exudyn's ANCFCable2D (8 elements, rho_inf 0.9, 1 ms), released straight at rest: uy(0.25 s)
// = -0.24241 m, uy(0.5 s) = -0.32982 m, first trough -0.3344 m at 0.404 s, 1.056 Hz over 10 s;
// within 1.5e-3 m and 0.5 %. The remaining differences (0.2-0.8 mm) are the peer's
// membrane locking: with the axial term fully integrated (4 Gauss points) flexid reproduces
// Exudyn's uy(0.5 s) and trough to 1e-4 m (-0.32981, -0.33439 at 0.404 s).
TEST(Dynamics, ExudynReleaseRun) {
  const BeamExperiment ex = paper_release(sanitized() ? 1.0 : 10.0);
  const MarkerPath<double, 2> p = simulate_marker(ex);
  EXPECT_NEAR(p.position_m[index_at(p, 0.25)].y(), -0.24241, 1.5e-3);
  EXPECT_NEAR(p.position_m[index_at(p, 0.5)].y(), -0.32982, 1.5e-3);
  size_t trough = 0;
  for (size_t i = 0; p.t_s[i] < 0.7; ++i)
    if (p.position_m[i].y() < p.position_m[trough].y()) trough = i;
  EXPECT_NEAR(p.position_m[trough].y(), -0.3344, 1.5e-3);
  EXPECT_NEAR(p.t_s[trough], 0.404, 0.005 * 0.404);
  std::printf("trough %.5f m at %.4f s\n", p.position_m[trough].y(), p.t_s[trough]);
  {
    BeamExperiment locked = paper_release(0.7);
    locked.structure.integration.axial_points = 4;
    const MarkerPath<double, 2> q = simulate_marker(locked);
    EXPECT_NEAR(q.position_m[index_at(q, 0.5)].y(), -0.32982, 1e-4);
    size_t tr = 0;
    for (size_t i = 0; i < q.t_s.size(); ++i)
      if (q.position_m[i].y() < q.position_m[tr].y()) tr = i;
    EXPECT_NEAR(q.position_m[tr].y(), -0.3344, 1e-4);
    EXPECT_NEAR(q.t_s[tr], 0.404, 1.5e-3);
  }
  if (!sanitized()) {
    std::vector<double> y;
    for (const auto& r : p.position_m) y.push_back(r.y());
    const double f = testing::spectral_peak_hz(y, 1e-3, 0.5, 2.0);
    std::printf("release oscillation %.4f Hz\n", f);
    EXPECT_NEAR(f, 1.056, 0.005 * 1.056);
  }
}

}  // namespace
}  // namespace flexid::ancf
