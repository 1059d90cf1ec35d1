// flexid report DIR [--experiment EXP.yaml] [--calibration CAL.yaml] [--video VIDEO] [--truth TRUE.yaml]
#include "report/verb_report.h"

#include <filesystem>
#include <iostream>
#include <memory>

#include "experiment_yaml.h"
#include "input_error.h"
#include "shape_overlays.h"
#include "verbs.h"

namespace flexid::app {

std::map<std::string, double> read_truth(const std::string& file) {
  const ExperimentFile ex = read_experiment_file(file);
  return std::visit(
      [](const auto& e) -> std::map<std::string, double> {
        return {{"youngs_modulus_pa", e.structure.reference_youngs_modulus_pa()},
                {"alpha_per_s", e.structure.damping.alpha_per_s},
                {"beta_s", e.structure.damping.beta_s}};
      },
      ex.experiment);
}

report::ReportOutput run_report(const ReportArgs& a) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(a.dir)) throw InputError(a.dir, "is not a folder");
  report::ReportInput in;
  in.out_dir = a.dir;
  in.title = a.title;
  in.video = a.video;
  const fs::path d(a.dir);
  in.track_csv = (d / "track.csv").string();
  in.identify_json = (d / "identify.json").string();
  in.fit_json = (d / "fit.json").string();
  if (fs::exists(d / "trace.csv")) in.trace_csv = (d / "trace.csv").string();
  in.shapes = shape_overlays(a.experiment, a.calibration, read_fitted_values(in.fit_json, in.identify_json));
  if (!a.truth.empty()) {
    in.truth = read_truth(a.truth);
    in.truth_source = a.truth;
  }
  return report::write_report(in);
}

Verb add_report(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "Write report.html and figures/ from the stage files in a folder");
  cmd->add_option("dir", a->dir, "folder with track.csv, identify.json, fit.json, trace.csv")->required();
  cmd->add_option("--experiment", a->experiment, "experiment.yaml (for the beam shapes)");
  cmd->add_option("--calibration", a->calibration, "calibration.yaml (for the beam shapes)");
  cmd->add_option("--video", a->video, "the footage (its first frame under the beam shapes)");
  cmd->add_option("--truth", a->truth, "experiment.yaml with the true parameters, to compare with");
  cmd->add_option("--title", a->title, "page title")->capture_default_str();
  return {cmd, [a] {
            const report::ReportOutput o = run_report(*a);
            std::cerr << "flexid report: " << o.figures << " interactive figures, " << o.pngs.size() << " PNG";
            for (const std::string& n : o.notes) std::cerr << "; " << n;
            std::cerr << std::endl;
            std::cout << o.html << std::endl;
          }};
}

}  // namespace flexid::app
