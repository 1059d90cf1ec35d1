// flexid report [DIR] [--track T.csv] [--identify ID.json] [--fit FIT.json] [--trace TRACE.csv]
// [--out OUT]: the report of the stage files in DIR (track.csv, identify.json, fit.json, trace.csv,
// as `flexid run` writes them) or of the files given; a stage whose file is neither given nor in
// DIR is "not run".
#pragma once

#include <map>
#include <string>

#include "report/report.h"

namespace flexid::app {

struct ReportArgs {
  std::string dir;          ///< holds the stage files; report.html and figures/ are written here (unless --out)
  std::string track, identify, fit, trace;  ///< stage files given one by one (over DIR's)
  std::string out;          ///< report.html and figures/ go here; default DIR
  std::string experiment;   ///< for the beam shapes and the experiment section
  std::string calibration;  ///< for the beam shapes and the experiment section
  std::string video;        ///< its first frame under the beam shapes; its header in the experiment section
  double fps = 0.0;         ///< > 0: the --fps the track was made with (stated on the page)
  std::string truth;        ///< an experiment.yaml with the true parameters (synthetic footage)
  std::string title = "flexid report";
};

/// The true values in an experiment.yaml (E, alpha, beta) under the report's truth keys.
std::map<std::string, double> read_truth(const std::string& experiment_yaml);

report::ReportOutput run_report(const ReportArgs& args);

}  // namespace flexid::app
