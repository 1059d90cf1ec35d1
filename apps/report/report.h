// The report of a run: one self-contained HTML page with interactive Vega-Lite figures (the
// library inlined), PNG copies of each figure for a paper (gnuplot's pngcairo; OpenCV for the
// footage overlay), a table of the identified and fitted parameters with every warning beside the
// number it concerns, and the experiment (structure, footage, calibration, version, command). It
// reads the stages' files (interface.md); an unreadable file is a failed stage, shown with its
// error; a stage whose file was not given is "not run".
#pragma once

#include <map>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "report/chart_assets.h"

namespace flexid::app::report {

/// What happened to one stage of `flexid run` (track, identify, fit).
struct StageStatus {
  std::string name;   ///< "track", "identify", "fit"
  /// "ok"; "failed" (message: the error); "not run"; "untrusted" (it ran and wrote its result, which
  /// cannot be trusted; message: the reason).
  std::string state;
  std::string message;  ///< the error, the reason, or a note
  double seconds = 0.0;
};

/// The structure's shape at one instant, already in footage pixels (u right, v down: interface.md).
struct ShapeOverlay {
  double t_s = 0.0;    ///< the instant (the tracked marker at the nearest frame is circled)
  std::string label;   ///< its legend entry, e.g. "t = 0.125 s"
  std::vector<std::vector<cv::Point2d>> polylines_px;  ///< each an open line through (u, v) [px]
};

/// The shapes drawn over the footage's first frame (paper Fig. 6).
struct ShapeOverlays {
  std::vector<ShapeOverlay> instants;  ///< empty: no figure
  /// What they are, for the caption and the PNG: "simulated centrelines (the fitted E and alpha) at
  /// 9 instants over one period".
  std::string description;
  std::string problem;  ///< why `instants` is empty (shown as a note); empty: not asked for
};

/// The footage as its reader announces it, and which frame rate the track used and why.
struct FootageFacts {
  std::string file;         ///< empty: no footage named
  std::string format;       ///< "video (FFmpeg)", "image folder", "Photron MRAW"
  int width = 0, height = 0;  ///< [px]; 0: unknown
  long frames = -1;         ///< frames the file announces; -1: it does not say
  double fps_file = 0.0;    ///< the rate the file claims; 0: none
  std::string fps_file_source;  ///< where the file says it ("container", "fps file", ...)
  double fps_override = 0.0;    ///< > 0: --fps replaced the file's rate
  std::string problem;      ///< why the footage could not be opened; empty: it was
};

/// How the report came about: the command that made it and the one that reproduces the run.
struct Provenance {
  std::string version;       ///< flexid's version (CMake's PROJECT_VERSION)
  std::string command_line;  ///< the command that wrote the report, as typed
  std::string reproduce;     ///< `flexid run ...` with the files; empty: not enough known
};

struct ReportInput {
  std::string out_dir;  ///< report.html and figures/ are written here
  std::string title = "flexid report";
  std::string video;  ///< the footage: named on the page, its first frame under the shapes; may be empty
  std::string video2;  ///< camera 2's footage (a stereo run): named on the page; empty: one camera
  std::string track_csv, identify_json, fit_json, trace_csv;  ///< empty: not given
  /// From `flexid run`, or `flexid report`'s "not run" for the files it was not given; a stage
  /// not listed is inferred from its file.
  std::vector<StageStatus> stages;
  std::string experiment_yaml, calibration_yaml;  ///< the experiment section's; empty: not given
  FootageFacts footage;                           ///< the experiment section's footage
  Provenance provenance;
  /// Known true values to compare with (keys youngs_modulus_pa, alpha_per_s, beta_s, f1_hz, ...).
  std::map<std::string, double> truth;
  std::string truth_source;  ///< where the truth came from
  ShapeOverlays shapes;      ///< Fig. 6 (apps/shape_overlays.h makes the beam's)
  /// The charting library inlined into the page; with an empty script the page shows the PNG
  /// figures instead and says why (`problem`).
  ChartLibrary charts = chart_library();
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
