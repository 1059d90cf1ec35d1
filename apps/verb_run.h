// flexid run VIDEO --experiment EXP.yaml --calibration CAL.yaml [--fps F] --out DIR: track,
// identify, fit (with its trace) and report, one after the other. Two cameras: flexid run LEFT
// RIGHT --calibration STEREO.yaml: the stereo track, and the fit of its 3D path.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "report/report.h"

namespace flexid::app {

struct RunArgs {
  std::string video;   ///< camera 1's footage
  std::string video2;  ///< camera 2's (a stereo pair); empty: one camera
  /// Two cameras: > 0 corrects each view for the oblique image of the target's disk (its outer
  /// diameter [m], track's --target-diameter-m); target_ring its ring width / outer radius.
  double target_diameter_m = 0.0;
  double target_ring = 0.3;
  bool target_ring_given = false;  ///< --target-ring was typed (refused where it has no effect)
  std::string experiment;
  std::string calibration;
  double fps = 0.0;  ///< > 0 overrides the footage's frame rate
  std::string out;   ///< DIR: track.csv, identify.json, fit.json, trace.csv, report.html, figures/
  std::string title;
  std::map<std::string, double> truth;  ///< true values for the report (the demo's synthetic footage)
  std::string truth_source;
  std::string uncertainty;  ///< the fit's --uncertainty (full or quick; empty: full)
  /// Called with each stage's name ("track", "identify", "fit", "report") as it starts, when given.
  std::function<void(const std::string& stage)> on_stage;
};

struct RunResult {
  std::vector<report::StageStatus> stages;
  report::ReportOutput report;
  bool ok = false;
  std::string failed_stage, error;  ///< the first stage that failed, and its one-line error
  /// "stage: reason" of each stage whose result is written but cannot be trusted (state "untrusted").
  std::vector<std::string> untrusted;
};

/// Runs every stage, keeps the files of those that succeeded, writes the report in any case.
/// Throws InputError when DIR cannot be created, and, before anything is written, when the footage
/// and the calibration do not match (two videos need two cameras, one video one camera or the
/// planar form) or a two-camera option is given with one video.
RunResult run_pipeline(const RunArgs& args);

/// run_pipeline, then an InputError (exit code 2) naming the failed stage when one failed, or an
/// UntrustedResult (exit code 3) when a stage's result cannot be trusted.
void run_run(const RunArgs& args);

/// The untrusted stages and their reasons on one line.
std::string untrusted_summary(const RunResult& r);

}  // namespace flexid::app
