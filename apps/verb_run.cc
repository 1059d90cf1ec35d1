// flexid run: the paper's workflow in one command, for a beam or a plate, from one camera or two.
// Each stage is the work of the verb of the same name (track_to_csv, identify_track, fit_track), so
// `run` and the verbs cannot drift apart; the values pass from stage to stage in memory. From two
// cameras the track is triangulated and the fit compares the 3D path (x_m, y_m, and z_m for a plate).
#include "verb_run.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "atomic_file.h"
#include "calibration_yaml.h"
#include "experiment_yaml.h"
#include "input_error.h"
#include "option_checks.h"
#include "report/footage_facts.h"
#include "report/provenance.h"
#include "shape_overlays.h"
#include "verb_fit.h"
#include "verb_identify.h"
#include "verb_track.h"
#include "verbs.h"

namespace flexid::app {

namespace fs = std::filesystem;

namespace {

// A stage returns "" or, when its result is written but cannot be trusted, the reason.
struct Stage {
  std::string name, doing;
  std::function<std::string()> run;
};

// Runs stage k of total unless an earlier one failed; its status, and the failure, into *r.
void run_stage(const Stage& s, int k, int total, const RunArgs& a, RunResult* r) {
  report::StageStatus st{s.name, "not run", "", 0.0};
  if (!r->failed_stage.empty()) {
    st.message = "not run: " + r->failed_stage + " failed";
    r->stages.push_back(st);
    return;
  }
  std::cerr << "flexid run: [" << k << "/" << total << "] " << s.doing << " ..." << std::endl;
  if (a.on_stage) a.on_stage(s.name);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const std::string untrusted = s.run();
    st.state = untrusted.empty() ? "ok" : "untrusted";
    st.message = untrusted;
    if (!untrusted.empty()) r->untrusted.push_back(s.name + ": " + untrusted);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    st.state = "failed";
    st.message = msg;
    r->failed_stage = s.name;
    r->error = msg;
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream line;
  line.precision(3);
  line << "flexid run: [" << k << "/" << total << "] " << s.name << " " << st.state << " in " << st.seconds << " s";
  if (!st.message.empty()) line << ": " << st.message;
  std::cerr << line.str() << std::endl;
  r->stages.push_back(st);
}

// The cameras the calibration holds against the footage given, before anything is written: two
// videos need two cameras, two cameras two videos; the target's options correct two views only.
// A calibration that cannot be read is left to the track stage (its failure is in the report).
void check_cameras(const RunArgs& a) {
  const bool stereo = !a.video2.empty();
  if (!stereo && a.target_diameter_m > 0)
    throw InputError("--target-diameter-m", "corrects the triangulation of two cameras; one video was given");
  if (!stereo && a.target_ring_given)
    throw InputError("--target-ring", "describes the target of two cameras' oblique-disk correction; one video was given");
  if (stereo && a.target_ring_given && !(a.target_diameter_m > 0))
    throw InputError("--target-ring", "has no effect without --target-diameter-m (the target whose oblique image is corrected)");
  size_t cameras = 0;
  try {
    cameras = read_calibration(a.calibration).cameras.size();
  } catch (const InputError&) {
    return;
  }
  if (stereo && cameras != 2)
    throw InputError(a.calibration, std::string("holds ") + (cameras == 0 ? "a planar calibration" : "one camera") +
                                        ", and `flexid run` was given two videos (" + a.video + ", " + a.video2 +
                                        "): two cameras need a stereo calibration ('cameras:' with two entries)");
  if (!stereo && cameras == 2)
    throw InputError(a.calibration, "holds two cameras (a stereo pair), and `flexid run` was given one video: give both "
                                    "cameras' footage, flexid run LEFT RIGHT");
}

// The options of a two-camera run as typed, for the report's reproducing command.
std::string stereo_options(const RunArgs& a) {
  if (!(a.target_diameter_m > 0)) return "";
  std::ostringstream o;
  o.precision(12);
  o << " --target-diameter-m " << a.target_diameter_m;
  if (a.target_ring_given) o << " --target-ring " << a.target_ring;
  return o.str();
}

std::string report_title(const RunArgs& a) {
  if (!a.title.empty()) return a.title;
  std::string t = "flexid report: " + fs::path(a.video).filename().string();
  if (!a.video2.empty()) t += " + " + fs::path(a.video2).filename().string();
  return t;
}

}  // namespace

RunResult run_pipeline(const RunArgs& a) {
  check_cameras(a);
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec || !fs::is_directory(a.out)) throw InputError(a.out, "cannot create the output folder: " + ec.message());
  const fs::path dir(a.out);
  const std::string track_csv = (dir / "track.csv").string(), id_json = (dir / "identify.json").string(),
                    fit_json = (dir / "fit.json").string(), trace_csv = (dir / "trace.csv").string();
  // A previous run's files would be taken for this run's: remove them first.
  for (const std::string& f : {track_csv, id_json, fit_json, trace_csv}) fs::remove(f, ec);
  fs::remove(dir / "report.html", ec);

  RunResult r;
  // The stages hand their values on in memory; each still writes its file. The experiment is read
  // once, by the first stage that needs it.
  std::optional<TrackTable> table;
  std::optional<ExperimentFile> experiment;
  std::optional<tracker::CameraCalibration> calibration;
  auto read_experiment_once = [&]() -> const ExperimentFile& {
    if (!experiment) experiment = read_experiment_file(a.experiment);
    return *experiment;
  };
  const std::vector<Stage> stages = {
      {"track", "tracking " + a.video + (a.video2.empty() ? "" : " and " + a.video2),
       [&] {
         TrackArgs t;
         t.video = a.video;
         t.video2 = a.video2;
         t.target_diameter_m = a.target_diameter_m;
         t.target_ring = a.target_ring;
         t.target_ring_given = a.target_ring_given;
         t.calibration = a.calibration;
         t.fps = a.fps;
         t.progress = false;
         const TrackResult tr = track_to_csv(t);
         write_file_atomically(track_csv, tr.csv);
         std::cerr << tr.summary << std::endl;
         std::istringstream in(tr.csv);
         table = parse_track_csv(in, track_csv);
         return std::string();
       }},
      {"identify", "identifying modes, damping and E",
       [&] {
         const IdentifyResult id = identify_track(*table, "y_m", &read_experiment_once());
         write_file_atomically(id_json, id.json.dump(1) + "\n");
         std::cerr << "flexid identify: " << id.summary << std::endl;
         return identify::untrusted_reason(id.warnings);
       }},
      {"fit", "fitting E and alpha (ANCF simulation, Ceres)",
       [&] {
         calibration = read_calibration(a.calibration);
         // Two cameras: the triangulated path in the world is what the fit compares (no camera's pixels).
         const bool stereo = !a.video2.empty();
         FitArgs f;
         f.calibration = stereo ? "" : a.calibration;
         f.uncertainty = a.uncertainty;
         const FitRun fr = fit_track(read_experiment_once(), *table, stereo ? std::nullopt : calibration, f);
         AtomicFile trace(trace_csv);
         write_trace(trace.stream(), fr);
         trace.commit();
         write_file_atomically(fit_json, fr.json.dump(2) + "\n");
         for (const identify::Warning& w : fr.summary.warnings)
           std::cerr << "flexid fit: " << identify::severity_name(w.severity) << ": " << w.text << std::endl;
         return identify::untrusted_reason(fr.summary.warnings);
       }},
  };
  const int total = static_cast<int>(stages.size()) + 1;
  int k = 0;
  for (const Stage& s : stages) run_stage(s, ++k, total, a, &r);

  std::cerr << "flexid run: [" << total << "/" << total << "] writing the report ..." << std::endl;
  if (a.on_stage) a.on_stage("report");
  report::ReportInput in;
  in.out_dir = a.out;
  in.title = report_title(a);
  in.video = a.video;
  in.video2 = a.video2;
  // Only the files this run made (a failed stage left none).
  in.track_csv = fs::exists(track_csv) ? track_csv : "";
  in.identify_json = fs::exists(id_json) ? id_json : "";
  in.fit_json = fs::exists(fit_json) ? fit_json : "";
  in.trace_csv = fs::exists(trace_csv) ? trace_csv : "";
  const FittedValues fitted = read_fitted_values(in.fit_json, in.identify_json);
  if (experiment && calibration) {
    in.shapes = shape_overlays(experiment->experiment, *calibration, fitted);
  } else {
    in.shapes = shape_overlays(a.experiment, a.calibration, fitted);  // a stage before them failed
  }
  in.stages = r.stages;
  in.experiment_yaml = a.experiment;
  in.calibration_yaml = a.calibration;
  in.footage = report::footage_facts(a.video, a.fps);
  in.provenance = {report::flexid_version(), report::process_command_line(),
                   report::run_command(a.video, a.experiment, a.calibration, a.fps, a.out, a.video2, stereo_options(a))};
  in.truth = a.truth;
  in.truth_source = a.truth_source;
  r.report = report::write_report(in);
  r.ok = r.failed_stage.empty();
  std::cerr << "flexid run: report " << r.report.html << " (" << r.report.figures << " figures, "
            << r.report.pngs.size() << " PNG)" << std::endl;
  return r;
}

void run_run(const RunArgs& a) {
  const RunResult r = run_pipeline(a);
  if (!r.ok)
    throw InputError(a.video, "the " + r.failed_stage + " stage failed (" + r.error + "); the files of the stages " +
                                  "before it and the report are in " + a.out);
  if (!r.untrusted.empty()) throw UntrustedResult(untrusted_summary(r));
}

std::string untrusted_summary(const RunResult& r) {
  std::string s;
  for (const std::string& u : r.untrusted) s += (s.empty() ? "" : "; ") + u;
  return s;
}

Verb add_run(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Track, identify, fit and report: the whole workflow on one video (or a stereo pair)");
  auto footage = std::make_shared<std::vector<std::string>>();
  cmd->add_option("video", *footage,
                  "VIDEO: a video file, an image folder, or a Photron .cih; two (LEFT RIGHT) with a stereo calibration")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--experiment", a->experiment, "experiment.yaml (E is the fit's starting value)")->required();
  cmd->add_option("--calibration", a->calibration, "calibration.yaml (two cameras for two videos)")->required();
  cmd->add_option("--fps", a->fps, "frame rate [1/s], overriding the footage's")->check(check::positive());
  cmd->add_option("--out", a->out, "DIR for track.csv, identify.json, fit.json, trace.csv, report.html")->required();
  cmd->add_option("--title", a->title, "the report's title");
  cmd->add_option("--target-diameter-m", a->target_diameter_m,
                  "two videos only: the target's outer diameter [m]; corrects each view for the oblique image of its "
                  "disk (as track's)")
      ->check(check::positive());
  CLI::Option* ring = cmd->add_option("--target-ring", a->target_ring,
                                      "two videos, with --target-diameter-m: ring width / outer radius, in [0, 1) (default 0.3)")
                          ->check(check::number_in(0.0, 1.0, false, true));
  add_uncertainty_option(cmd, &a->uncertainty);
  return {cmd, [a, footage, ring] {
            a->video = footage->at(0);
            a->video2 = footage->size() > 1 ? footage->at(1) : "";
            a->target_ring_given = ring->count() > 0;
            run_run(*a);
          }};
}

}  // namespace flexid::app
