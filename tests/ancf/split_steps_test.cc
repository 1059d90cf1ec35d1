// Steps Newton cannot take, split as far as the local error estimate requires (generalized_alpha.h;
// IntegratorOptions::min_step_s and local_error_tolerance): the paper case at 5 and 10 ms against
// the 1 ms run, which is never split and unchanged from fixed-step generalized-alpha.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "flexid/ancf/generalized_alpha.h"
#include "paper_case.h"

namespace flexid::ancf {
namespace {

using testing::paper_release;
using testing::sanitized;

struct SimRun {
  MarkerPath<double, 2> path;
  IntegratorSummary summary;
};

SimRun run(double duration_s, double step_s) {
  SimRun r;
  r.path = simulate_marker(paper_release(duration_s, step_s), &r.summary);
  return r;
}

// Sanitized builds run 2 s (the first split of both coarse runs is before 1.9 s), Release 10 s.
double duration() { return sanitized() ? 2.0 : 10.0; }

const SimRun& fine_run() {
  static const SimRun r = run(duration(), 1e-3);
  return r;
}

// The largest distance [m] between the tips of `coarse` and the 1 ms run at the coarse samples up to t_max.
double largest_gap(const SimRun& coarse, double t_max) {
  const SimRun& fine = fine_run();
  double gap = 0.0;
  for (size_t i = 0; i < coarse.path.size() && coarse.path.t_s[i] <= t_max + 1e-9; ++i) {
    const size_t j = static_cast<size_t>(std::lround(coarse.path.t_s[i] / 1e-3));
    EXPECT_NEAR(fine.path.t_s[j], coarse.path.t_s[i], 1e-9);
    gap = std::max(gap, (fine.path.position_m[j] - coarse.path.position_m[i]).norm());
  }
  return gap;
}

double first_mode_hz(const SimRun& r) {
  std::vector<double> y;
  for (const auto& p : r.path.position_m) y.push_back(p.y());
  return testing::spectral_peak_hz(y, r.path.t_s[1] - r.path.t_s[0], 0.8, 1.4);
}

// Recorded from the fixed-step code before splitting existed (%.17g of the 1 ms run's last sample):
// at 1 ms no step is split and the path is what it was. Bit for bit until the banded solve's
// arithmetic was reordered (docs/performance.md); since then within 1e-9 m (measured 7e-11 m over
// the whole run: round-off, the same Newton iterations).
TEST(SplitSteps, OneMillisecondRunIsUnchanged) {
  const SimRun& r = fine_run();
  EXPECT_EQ(r.summary.substepped_steps, 0);
  EXPECT_EQ(r.summary.substeps, 0);
  EXPECT_EQ(r.summary.smallest_step_s, 1e-3);
  ASSERT_EQ(r.path.size(), static_cast<size_t>(std::lround(duration() / 1e-3)) + 1);
  const Eigen::Vector2d tip = r.path.position_m.back();
  if (sanitized()) {
    EXPECT_NEAR(tip.x(), 0.39634686093407501, 1e-9);
    EXPECT_NEAR(tip.y(), -0.051440302829635937, 1e-9);
  } else {
    EXPECT_NEAR(tip.x(), 0.069827221713392645, 1e-9);
    EXPECT_NEAR(tip.y(), -0.33079222362246741, 1e-9);
  }
}

// 5 and 10 ms: before splitting, the run ended with SimulationError at 1.885 s and 0.91 s. Now it
// completes with the output at the asked times; the tip stays within 2 mm of the 1 ms run over the
// first second (the full steps before the first split: 0.31 and 0.60 mm measured) and the first
// mode's frequency within 0.2 % (1 ms and 0.5 ms differ by 0.005 %; measured 5 ms: see docs/ancf.md).
void expect_close_to_fine_run(double step_s) {
  const SimRun r = run(duration(), step_s);
  ASSERT_EQ(r.path.size(), static_cast<size_t>(std::lround(duration() / step_s)) + 1);
  EXPECT_NEAR(r.path.t_s.back(), duration(), 1e-12);
  EXPECT_GT(r.summary.substepped_steps, 0);
  EXPECT_GT(r.summary.substeps, r.summary.substepped_steps);
  EXPECT_LT(r.summary.smallest_step_s, step_s);
  EXPECT_GE(r.summary.smallest_step_s, 1e-6);  // min_step_s
  EXPECT_LE(r.summary.max_local_error, 2e-4);  // the beam's local_error_tolerance
  EXPECT_LT(largest_gap(r, 1.0), 2e-3);
  if (!sanitized()) {
    const double f_fine = first_mode_hz(fine_run()), f = first_mode_hz(r);
    EXPECT_NEAR(f_fine, 1.0536, 1e-3);  // docs/ancf.md: the release oscillation, 10 s at 1 ms
    EXPECT_NEAR(f / f_fine - 1.0, 0.0, 2e-3);
  }
}

TEST(SplitSteps, FiveMillisecondRunCompletesNearTheOneMillisecondRun) { expect_close_to_fine_run(5e-3); }
TEST(SplitSteps, TenMillisecondRunCompletesNearTheOneMillisecondRun) { expect_close_to_fine_run(1e-2); }

// With min_step_s at half the step only one halving is allowed: the 10 ms run without error
// control fails loudly, naming the time and the smallest substep, at the first step Newton cannot
// take in 5 ms substeps either (0.91 s before splitting existed).
TEST(SplitSteps, FailsLoudlyBelowTheSmallestStep) {
  BeamExperiment ex = paper_release(1.5, 1e-2);
  ex.simulation.integrator.min_step_s = 5e-3;
  ex.simulation.integrator.local_error_tolerance = std::numeric_limits<double>::infinity();
  try {
    simulate_marker(ex);
    ADD_FAILURE() << "no SimulationError";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("simulation failed at t ="), std::string::npos) << what;
    EXPECT_NE(what.find("substeps down to 0.005 s"), std::string::npos) << what;
    EXPECT_GT(e.time_reached(), 0.3);
    EXPECT_LT(e.time_reached(), 1.0);
  }
}

// The fit differentiates through simulations: a ceres::Jet run of a split run takes the same
// substeps as the double run (every decision reads value parts; the derivative parts get their own
// iterations after the values converged), so its values are the double run's to round-off (Newton
// runs on them in double; the marker is then evaluated on Jets) and its derivatives finite.
// (Central differences are no reference here: a run 1e-4 stiffer takes one substep more or less,
// which moves the tip by the local error, ~1e-5 m, far above h * dtip.)
TEST(SplitSteps, JetRunSplitsLikeTheDoubleRun) {
  using Jet2 = ceres::Jet<double, 2>;
  BeamExperiment ex = paper_release(sanitized() ? 1.0 : 1.2, 1e-2);
  ex.simulation.integrator.tolerance = 1e-12;
  const CantileverModel model(ex.structure);
  Parameters<double> pd;
  pd.alpha_per_s = 0.3;
  Parameters<Jet2> pj;
  pj.stiffness_factor = Jet2(1.0, 0);
  pj.alpha_per_s = Jet2(0.3, 1);
  IntegratorSummary sj, sd;
  const MarkerPath<double, 2> td = simulate_marker(model, ex, pd, &sd);
  for (bool thread : {false, true}) {  // serially, and with the values from a double run on a second thread
    SCOPED_TRACE(::testing::Message() << "derivative_thread " << thread);
    ex.simulation.integrator.derivative_thread = thread;
    const MarkerPath<Jet2, 2> tj = simulate_marker(model, ex, pj, &sj);
    EXPECT_GT(sd.substepped_steps, 0);
    EXPECT_EQ(sj.substepped_steps, sd.substepped_steps);
    EXPECT_EQ(sj.substeps, sd.substeps);
    EXPECT_EQ(sj.rejected_substeps, sd.rejected_substeps);
    EXPECT_EQ(sj.newton_iterations, sd.newton_iterations);
    ASSERT_EQ(tj.size(), td.size());
    for (size_t i = 0; i < td.size(); ++i)
      for (int k = 0; k < 2; ++k) {
        ASSERT_NEAR(tj.position_m[i][k].a, td.position_m[i][k], 1e-14) << "t = " << td.t_s[i];
        ASSERT_TRUE(std::isfinite(tj.position_m[i][k].v[0]) && std::isfinite(tj.position_m[i][k].v[1]));
      }
    EXPECT_GT(std::abs(tj.position_m.back()[1].v[0]), 1e-3);  // the derivatives are not trivially zero
  }
}

}  // namespace
}  // namespace flexid::ancf
