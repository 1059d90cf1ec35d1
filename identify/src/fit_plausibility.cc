// Part of stage 4: checks that the fitted motion is the measured one. A fit can converge with a
// small standard error and still be absurd: damping so large that the simulation stops moving
// (the best a model can do with a track whose motion it cannot follow, e.g. one that starts at rest
// before the release), or a simulation that explains little of the measured motion.
#include <cmath>

#include "fit_stages.h"
#include "flexid/identify/fit.h"

namespace flexid::identify::detail {

namespace {

// The share of the measured coordinates' variance about their means that the residuals leave.
double unexplained_share(FitModel& model, const std::vector<double>& r) {
  const int d = model.dimensions();
  const size_t n = model.track().size();
  const double w = model.observation().metres_per_unit();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < n; ++k) mean += model.observation().measured(model.track(), k);
  mean /= static_cast<double>(n);
  double total = 0.0, residual = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d e = model.observation().measured(model.track(), k) - mean;
    for (int c = 0; c < d; ++c) total += w * w * e[c] * e[c];
  }
  for (double v : r) residual += v * v;
  return total > 0.0 ? residual / total : 0.0;
}

}  // namespace

void warn_implausible_motion(FitModel& model, const std::vector<double>& r, const FitOptions& o, FitSummary* s) {
  const double share = unexplained_share(model, r);
  if (share > o.max_unexplained_share)
    s->warnings.push_back({"poor_fit", Severity::kUntrusted,
                           "the simulation leaves " + format_number(100 * share) +
                               " % of the measured motion's variance unexplained (a track that starts before the "
                               "release, another event in it, or a wrong experiment file)",
                           ""});
  // Mass-proportional damping alone gives mode 1 zeta = alpha / (2 omega_1).
  const double period = estimation_window(model.track(), model.observation()).period_s;
  if (period > 0.0) {
    const double zeta = s->alpha_per_s * period / (4.0 * M_PI);
    if (zeta > o.max_damping_ratio)
      s->warnings.push_back({"implausible_damping", Severity::kUntrusted,
                             "alpha " + format_number(s->alpha_per_s) + " 1/s is a damping ratio of " +
                                 format_number(zeta) + " at the measured period " + format_number(period) +
                                 " s: no free vibration decays that fast",
                             "alpha_per_s"});
  }
}

}  // namespace flexid::identify::detail
