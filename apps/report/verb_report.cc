// flexid report [DIR] [--track ..] [--identify ..] [--fit ..] [--trace ..] [--out OUT]
// [--experiment EXP.yaml] [--calibration CAL.yaml] [--video VIDEO] [--fps F] [--truth TRUE.yaml]
#include "report/verb_report.h"

#include <filesystem>
#include <iostream>
#include <memory>

#include "experiment_yaml.h"
#include "input_error.h"
#include "option_checks.h"
#include "report/footage_facts.h"
#include "report/provenance.h"
#include "shape_overlays.h"
#include "verbs.h"

namespace flexid::app {

namespace fs = std::filesystem;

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

namespace {

// A stage's file: the one given, else DIR's when it is there. Either is "ok" until the report reads
// it (an unreadable file is then its failure); with neither the stage did not run.
std::string stage_file(const ReportArgs& a, const std::string& given, const std::string& name, const std::string& stage,
                       std::vector<report::StageStatus>* stages) {
  std::string file = given;
  if (file.empty() && !a.dir.empty() && fs::exists(fs::path(a.dir) / name)) file = (fs::path(a.dir) / name).string();
  if (stage.empty()) return file;
  if (file.empty())
    stages->push_back({stage, "not run", a.dir.empty() ? "no " + name + " given" : "no " + name + " in " + a.dir, 0.0});
  else
    stages->push_back({stage, "ok", "", 0.0});
  return file;
}

}  // namespace

report::ReportOutput run_report(const ReportArgs& a) {
  if (!a.dir.empty() && !fs::is_directory(a.dir)) throw InputError(a.dir, "is not a folder");
  if (a.dir.empty() && a.out.empty()) throw InputError("--out", "give DIR or --out OUT (where the report goes)");
  report::ReportInput in;
  in.out_dir = a.out.empty() ? a.dir : a.out;
  in.title = a.title;
  in.video = a.video;
  in.track_csv = stage_file(a, a.track, "track.csv", "track", &in.stages);
  in.identify_json = stage_file(a, a.identify, "identify.json", "identify", &in.stages);
  in.fit_json = stage_file(a, a.fit, "fit.json", "fit", &in.stages);
  in.trace_csv = stage_file(a, a.trace, "trace.csv", "", &in.stages);
  in.shapes = shape_overlays(a.experiment, a.calibration, read_fitted_values(in.fit_json, in.identify_json));
  in.experiment_yaml = a.experiment;
  in.calibration_yaml = a.calibration;
  in.footage = report::footage_facts(a.video, a.fps);
  in.provenance = {report::flexid_version(), report::process_command_line(),
                   report::run_command(a.video, a.experiment, a.calibration, a.fps, in.out_dir)};
  if (!a.truth.empty()) {
    in.truth = read_truth(a.truth);
    in.truth_source = a.truth;
  }
  return report::write_report(in);
}

Verb add_report(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "Write report.html and figures/ from the stage files in a folder");
  cmd->add_option("dir", a->dir, "folder with track.csv, identify.json, fit.json, trace.csv");
  cmd->add_option("--track", a->track, "TRACK.csv (instead of DIR's)");
  cmd->add_option("--identify", a->identify, "ID.json (instead of DIR's)");
  cmd->add_option("--fit", a->fit, "FIT.json (instead of DIR's)");
  cmd->add_option("--trace", a->trace, "the fit's trace CSV (instead of DIR's)");
  cmd->add_option("--out", a->out, "OUT: where report.html and figures/ go (default DIR)");
  cmd->add_option("--experiment", a->experiment, "experiment.yaml (the beam shapes; stated on the page)");
  cmd->add_option("--calibration", a->calibration, "calibration.yaml (the beam shapes; stated on the page)");
  cmd->add_option("--video", a->video, "the footage (its first frame under the beam shapes; its header stated)");
  cmd->add_option("--fps", a->fps, "the --fps the track was made with, stated on the page")->check(check::positive());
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
