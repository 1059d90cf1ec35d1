// flexid report DIR: the report of the stage files in DIR (track.csv, identify.json, fit.json,
// trace.csv), as `flexid run` writes it.
#pragma once

#include <map>
#include <string>

#include "report/report.h"

namespace flexid::app {

struct ReportArgs {
  std::string dir;          ///< holds the stage files; report.html and figures/ are written here
  std::string experiment;   ///< for the beam shapes
  std::string calibration;  ///< for the beam shapes
  std::string video;        ///< its first frame under the beam shapes
  std::string truth;        ///< an experiment.yaml with the true parameters (synthetic footage)
  std::string title = "flexid report";
};

/// The true values in an experiment.yaml (E, alpha, beta) under the report's truth keys.
std::map<std::string, double> read_truth(const std::string& experiment_yaml);

report::ReportOutput run_report(const ReportArgs& args);

}  // namespace flexid::app
