// The report of a run: one self-contained HTML page with interactive Vega-Lite figures (the
// library inlined), PNG copies of each figure for a paper (gnuplot's pngcairo; OpenCV for the
// footage overlay), and a table of the identified and fitted parameters. It reads the stages'
// files (interface.md); a missing or unreadable file is a failed stage, shown with its error.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace flexid::app::report {

/// What happened to one stage of `flexid run` (track, identify, fit).
struct StageStatus {
  std::string name;   ///< "track", "identify", "fit"
  std::string state;  ///< "ok", "failed", "not run"
  std::string message;  ///< the error, or a note
  double seconds = 0.0;
};

struct ReportInput {
  std::string out_dir;  ///< report.html and figures/ are written here
  std::string title = "flexid report";
  std::string video;        ///< the footage (its first frame under the beam shapes); may be empty
  std::string experiment;   ///< experiment.yaml (beam shapes); may be empty
  std::string calibration;  ///< calibration.yaml (world -> pixels for the shapes); may be empty
  std::string track_csv, identify_json, fit_json, trace_csv;  ///< empty: not given
  std::vector<StageStatus> stages;  ///< from `flexid run`; empty: inferred from the files
  /// Known true values to compare with (keys youngs_modulus_pa, alpha_per_s, beta_s, f1_hz, ...).
  std::map<std::string, double> truth;
  std::string truth_source;  ///< where the truth came from
};

struct ReportOutput {
  std::string html;                ///< path of report.html
  std::vector<std::string> pngs;   ///< PNG figures written
  std::vector<std::string> notes;  ///< what could not be drawn, and why
  int figures = 0;                 ///< interactive figures on the page
};

/// Writes the report. Never throws for a missing or bad stage file (that is shown on the page);
/// throws InputError only when out_dir cannot be written.
ReportOutput write_report(const ReportInput& input);

}  // namespace flexid::app::report
