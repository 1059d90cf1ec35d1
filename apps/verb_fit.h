// flexid fit: E and alpha (and optionally beta, t0, calibration, tip mass) matched to a track.
#pragma once

#include <optional>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "experiment_yaml.h"
#include "flexid/identify/fit.h"
#include "flexid/tracker/camera_model.h"
#include "track_csv.h"
#include "track_window.h"

namespace CLI {
class App;
}

namespace flexid::app {

struct FitArgs {
  std::string experiment;   ///< experiment.yaml (E is the starting value; an optional `fit:` section)
  std::string track;        ///< TRACK.csv (frames with quality 0 left out)
  std::string calibration;  ///< calibration.yaml; with one perspective camera the fit compares pixels
  std::string output;       ///< FIT.json; empty: stdout
  std::string trace;        ///< TRACE.csv; empty: none
  // Flags add to the experiment's `fit:` section: the options of the unknowns table that were given.
  std::set<std::string> fit_unknowns;
  std::optional<double> initial_time_shift_s, max_time_shift_s;
  std::string loss;  ///< squared, huber, cauchy; empty: the experiment's or squared
  std::optional<double> loss_scale_m;
  std::optional<int> max_iterations;
  bool no_estimates = false;
  bool verbose = false;
  /// "T0,T1": only the frames with T0 <= t_s <= T1, and the experiment's t = 0 (its release) at T0.
  std::string window;
  /// "full" (default): every component of the budget; "quick": without the simulations of the
  /// structure's inputs and of the refined mesh (listed under not_included).
  std::string uncertainty;
};

/// A fit's inputs as values, and what it produced (for `flexid run`, which has them in memory).
struct FitRun {
  identify::MeasuredPath measured;  ///< in the fit's time: the track's t_s minus time_origin_s
  double time_origin_s = 0.0;       ///< the window's T0 (0 without a window)
  identify::FitSummary summary;
  nlohmann::json json;
};

/// The fit of `track` by `experiment`'s simulation, with the options of the file and the flags of
/// args; through the calibration's perspective camera when it has one. Throws InputError.
FitRun fit_track(const ExperimentFile& experiment, const TrackTable& track,
                 const std::optional<tracker::CameraCalibration>& calibration, const FitArgs& args);
/// TRACE.csv of a fit (docs/formats.md).
void write_trace(std::ostream& out, const FitRun& fit);

/// Runs the fit and writes FIT.json (and the trace). A result that cannot be trusted (not
/// converged, rank-deficient, an unknown undetermined or at a bound, an implausible E) is written
/// with "trusted": false and its reason, then UntrustedResult is thrown (exit code 3); bad input or
/// a simulation that cannot run throw InputError.
void run_fit(const FitArgs& args);

/// `--uncertainty full|quick` (FitArgs::uncertainty), for fit and run.
void add_uncertainty_option(CLI::App* cmd, std::string* target);

}  // namespace flexid::app
