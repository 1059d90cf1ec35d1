// flexid fit: E and alpha (and optionally beta, t0, calibration, tip mass) matched to a track.
#pragma once

#include <optional>
#include <string>

namespace flexid::app {

struct FitArgs {
  std::string experiment;  ///< experiment.yaml (E is the starting value; an optional `fit:` section)
  std::string track;       ///< TRACK.csv (x_m, y_m; frames with quality 0 left out)
  std::string output;      ///< FIT.json; empty: stdout
  std::string trace;       ///< TRACE.csv (t_s,x_m,y_m,x_fit_m,y_fit_m); empty: none
  // Flags add to the experiment's `fit:` section.
  bool fit_beta = false, fit_time_shift = false, fit_calibration = false, fit_tip_mass = false;
  std::optional<double> initial_time_shift_s, max_time_shift_s;
  std::string loss;  ///< squared, huber, cauchy; empty: the experiment's or squared
  std::optional<double> loss_scale_m;
  std::optional<int> max_iterations;
  bool no_estimates = false;
  bool verbose = false;
};

/// Runs the fit and writes FIT.json (and the trace). A fit that does not converge or whose
/// covariance is rank-deficient is written with "converged": false and a one-line warning on
/// stderr (no exception); bad input or a simulation that cannot run throw InputError.
void run_fit(const FitArgs& args);

}  // namespace flexid::app
