// flexid fit EXP.yaml TRACK.csv [--calibration CAL.yaml] [-o FIT.json] [--trace TRACE.csv]: the Ceres
// fit of identify/fit.h, of a beam or a plate, in world coordinates or in a camera's pixels.
#include "verb_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>
#include <iostream>
#include <memory>

#include "atomic_file.h"
#include "calibration_yaml.h"
#include "camera_observation.h"
#include "fit_yaml.h"
#include "input_error.h"
#include "resource_limits.h"
#include "option_checks.h"
#include "verbs.h"
#include "uncertainty_json.h"
#include "warnings_json.h"

namespace flexid::app {

namespace {

// True when the column is there and has a value (an all-empty column is not measured).
bool has_values(const TrackTable& t, const std::string& name) {
  if (!t.has(name)) return false;
  const std::vector<double>& c = t.column(name);
  return std::any_of(c.begin(), c.end(), [](double v) { return !std::isnan(v); });
}

// The frames with quality > 0 and every column the fit reads (x_m, y_m; z_m; u_px, v_px), except
// those flagged repeated (no sample of their own).
identify::MeasuredPath measured_path(const TrackTable& t, bool world, bool with_z, bool pixels) {
  std::vector<std::string> names;
  if (world) names = {"x_m", "y_m"};
  if (with_z) names.push_back("z_m");
  if (pixels) names.insert(names.end(), {"u_px", "v_px"});
  std::vector<const std::vector<double>*> cols;
  for (const std::string& n : names) cols.push_back(&t.column(n));
  const std::vector<double>& q = t.column("quality");
  const std::vector<double>& ts = t.column("t_s");
  identify::MeasuredPath m;
  std::vector<std::vector<double>*> out;
  for (const std::string& n : names)
    out.push_back(n == "x_m" ? &m.x_m : n == "y_m" ? &m.y_m : n == "z_m" ? &m.z_m : n == "u_px" ? &m.u_px : &m.v_px);
  for (size_t i = 0; i < t.rows(); ++i) {
    bool ok = q[i] > 0.0 && !t.repeated(i);
    for (const auto* c : cols) ok = ok && !std::isnan((*c)[i]);
    if (!ok) continue;
    m.t_s.push_back(ts[i]);
    for (size_t c = 0; c < cols.size(); ++c) out[c]->push_back((*cols[c])[i]);
  }
  if (m.size() == 0) {
    std::string what = "no frame with quality > 0 and";
    for (size_t i = 0; i < names.size(); ++i) what += (i ? ", " : " ") + names[i];
    if (world && !pixels && !t.has_values("x_m") && !t.has_values("y_m") && t.has_values("u_px") && t.has_values("v_px"))
      throw InputError(t.file, what + ": the track has no calibration (x_m, y_m are empty); fit its pixels with "
                                      "--calibration CAL.yaml holding one perspective camera (cameras:), or track "
                                      "again with `flexid track --calibration CAL.yaml`");
    throw InputError(t.file, what + (world ? " (was the track made with a calibration?)" : ""));
  }
  return m;
}

identify::FitOptions fit_options(const ExperimentFile& ex, const FitArgs& a) {
  identify::FitOptions o = ex.fit;
  for (const std::string& option : a.fit_unknowns) o.*fit_option_flag(option) = true;
  if (a.initial_time_shift_s) o.initial_time_shift_s = *a.initial_time_shift_s;
  if (a.max_time_shift_s) o.max_time_shift_s = *a.max_time_shift_s;
  if (!a.loss.empty() && !parse_loss(a.loss, &o.loss))
    throw InputError("--loss", "must be squared, huber or cauchy, not '" + a.loss + "'");
  if (a.loss_scale_m) o.loss_scale_m = *a.loss_scale_m;
  if (a.max_iterations) o.max_iterations = *a.max_iterations;
  if (a.no_estimates) o.estimate_youngs_modulus = o.estimate_alpha = o.estimate_time_shift = false;
  if (a.uncertainty == "quick")
    o.uncertainty.refine_mesh = o.uncertainty.refine_step = o.uncertainty.structure_inputs = false;
  o.verbose = a.verbose;
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("flexid fit", e.what());
  }
  const bool tip_body = std::visit([](const auto& e) { return e.structure.tip_body.has_value(); }, ex.experiment);
  if (o.fit_tip_mass && !tip_body) throw InputError(ex.path, "--fit-tip-mass needs a tip_body");
  return o;
}

// NaN (an undetermined std) is written as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json fit_json(const identify::FitSummary& s, size_t samples) {
  nlohmann::json j;
  for (const identify::FitUnknownInfo& u : identify::fit_unknown_table())
    if (const identify::FitParameter* p = s.find(u.name)) {
      j[u.name] = number(p->value);
      j[u.std_name] = number(p->std);
    }
  j["time_shift_s"] = number(s.time_shift_s);
  j["rms_residual_m"] = number(s.rms_residual_m);
  j["iterations"] = s.iterations;
  j["converged"] = s.converged;
  j["correlation_youngs_modulus_alpha"] = number(s.correlation_e_alpha);
  j["termination"] = s.termination;
  add_warnings(s.warnings, &j);
  if (!s.trusted()) j["warning"] = identify::untrusted_reason(s.warnings);  // the earlier key, kept
  j["model"] = s.model;
  j["observation"] = s.observation;
  j["dimensions"] = s.dimensions;
  j["samples"] = samples;
  j["residuals"] = s.residuals;
  j["residual_std_m"] = number(s.residual_std_m);
  j["reciprocal_condition"] = number(s.reciprocal_condition);
  nlohmann::json params = nlohmann::json::array(), cov = nlohmann::json::array();
  for (const identify::FitParameter& p : s.parameters)
    params.push_back({{"name", p.name}, {"start", number(p.start)}, {"initial", number(p.initial)},
                      {"value", number(p.value)}, {"std", number(p.std)}});
  j["parameters"] = params;
  for (int r = 0; r < s.covariance.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < s.covariance.cols(); ++c) row.push_back(number(s.covariance(r, c)));
    cov.push_back(row);
  }
  j["covariance"] = cov;
  j["starting_estimates"] = s.estimate_log;
  j["simulations"] = {{"double", s.double_simulations}, {"jet", s.jet_simulations}, {"failed", s.failed_simulations}};
  j["seconds"] = {{"estimates", s.seconds_estimates}, {"least_squares", s.seconds_least_squares},
                  {"total", s.seconds_total}};
  add_uncertainty(s.uncertainty, &j);
  j["report"] = s.brief_report();
  return j;
}

// A perspective calibration's camera 1, when it has exactly one camera.
const tracker::PerspectiveCamera* single_camera(const std::optional<tracker::CameraCalibration>& c,
                                                const std::string& file) {
  if (!c || !c->is_perspective()) return nullptr;
  if (c->cameras.size() != 1)
    throw InputError(file, "a stereo calibration: fit a track triangulated from both cameras (x_m, y_m, z_m) "
                           "without --calibration");
  return &c->cameras.front();
}

// The track's rows in the window, with the window's start as time 0 (the experiment's release).
TrackTable windowed(const TrackTable& table, const TimeWindow& w) {
  TrackTable out = window_rows(table, w);
  for (double& t : out.columns.at("t_s")) t -= w.t0_s;
  return out;
}

}  // namespace

void add_uncertainty_option(CLI::App* cmd, std::string* target) {
  cmd->add_option("--uncertainty", *target,
                  "full (default): the whole budget; quick: without simulating the structure's inputs, a finer "
                  "mesh and a finer step (docs/uncertainty.md)")
      ->check(CLI::IsMember({"full", "quick"}));
}

namespace {

// The fit simulates up to the track's last t_s (plus the time shift's bound), several times over:
// its steps' memory before the first simulation.
void require_fit_memory(const ExperimentFile& ex, const TrackTable& table, const identify::FitOptions& o) {
  double t_last = 0.0;
  for (const double t : table.column("t_s"))
    if (std::isfinite(t) && t > t_last) t_last = t;
  const double step = std::visit([](const auto& e) { return e.simulation.integrator.step_s; }, ex.experiment);
  const double steps = (t_last + o.max_time_shift_s) / step;
  char what[200];
  std::snprintf(what, sizeof what, "fitting up to t_s = %.6g s with simulation.step_s = %.3g s (%.3g steps, 4 paths kept)", t_last, step, steps);
  require_memory(table.file, 0, 4.0 * steps * kBytesPerSimulatedStep, what);
}

}  // namespace

FitRun fit_track(const ExperimentFile& ex, const TrackTable& full_table,
                 const std::optional<tracker::CameraCalibration>& calibration, const FitArgs& a) {
  const identify::FitOptions o = fit_options(ex, a);
  std::optional<TimeWindow> window;
  std::string detected;
  if (!a.window.empty()) {
    window = parse_time_window(a.window);
  } else if (!o.fit_time_shift) {  // a fitted t0 is the user's way to place the release
    window = detected_free_decay(full_table, {"x_m", "y_m", "z_m", "u_px", "v_px"}, &detected);
  }
  std::optional<TrackTable> cut;  // the window's rows; without one the track is used as it is
  if (window) cut = windowed(full_table, *window);
  const TrackTable& table = cut ? *cut : full_table;
  const tracker::PerspectiveCamera* camera = single_camera(calibration, a.calibration);
  // A plate is fitted in 3D when the track has z_m; through a camera, in its pixels.
  const bool with_z = ex.is_plate() && !camera && has_values(table, "z_m");
  FitRun run;
  require_fit_memory(ex, table, o);
  run.measured = measured_path(table, !camera || has_values(table, "x_m"), with_z, camera != nullptr);
  std::unique_ptr<identify::Observation> observation;
  if (camera) {
    const cv::Point3d ref = camera->ray_meets_plane_z({run.measured.u_px[0], run.measured.v_px[0]}, 0.0);
    observation = camera_observation(*camera, Eigen::Vector3d(ref.x, ref.y, ref.z));
  }
  try {
    run.summary = identify::fit(ex.experiment, run.measured, o, observation.get());
  } catch (const identify::FitError& e) {
    throw InputError(ex.path, e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(table.file, e.what());
  }
  run.json = fit_json(run.summary, run.measured.size());
  if (window) {
    run.time_origin_s = window->t0_s;
    run.json["window"] = {{"t0_s", window->t0_s}, {"t1_s", window->t1_s}};
    run.json["time_origin_s"] = window->t0_s;
    if (!detected.empty()) {
      run.json["window_source"] = detected;
      run.summary.warnings.push_back({"free_decays", identify::Severity::kWarning,
                                      detected + "; --window T0,T1 chooses another", ""});
      add_warnings(run.summary.warnings, &run.json);
    }
  }
  return run;
}

void write_trace(std::ostream& out, const FitRun& f) {
  const identify::MeasuredPath& m = f.measured;
  const identify::FitSummary& s = f.summary;
  const bool plate = s.model == "plate", pixels = s.observation == "camera";
  // Through a camera the measurement is the pixel: the track's x_m, y_m (the pixel's ray on z = 0)
  // are not the marker's position when it leaves that plane, so they are not written as measured.
  const bool world = m.x_m.size() == m.size() && !pixels;
  out << "t_s,x_m,y_m,x_fit_m,y_fit_m" << (plate ? ",z_m,z_fit_m" : "") << (pixels ? ",u_px,v_px,u_fit_px,v_fit_px" : "")
      << "\n";
  char cell[64];
  auto put = [&](bool have, double v, const char* fmt) {
    if (have) {
      std::snprintf(cell, sizeof cell, fmt, v);
      out << cell;
    } else {
      out << ",";
    }
  };
  for (size_t k = 0; k < m.size(); ++k) {
    std::snprintf(cell, sizeof cell, "%.6f", m.t_s[k] + f.time_origin_s);
    out << cell;
    put(world, world ? m.x_m[k] : 0.0, ",%.9e");
    put(world, world ? m.y_m[k] : 0.0, ",%.9e");
    put(true, s.x_fit_m[k], ",%.9e");
    put(true, s.y_fit_m[k], ",%.9e");
    if (plate) {
      put(!m.z_m.empty(), m.z_m.empty() ? 0.0 : m.z_m[k], ",%.9e");
      put(true, s.z_fit_m[k], ",%.9e");
    }
    if (pixels) {
      put(true, m.u_px[k], ",%.5f");
      put(true, m.v_px[k], ",%.5f");
      put(true, s.predicted[k].x(), ",%.5f");
      put(true, s.predicted[k].y(), ",%.5f");
    }
    out << "\n";
  }
}

void run_fit(const FitArgs& a) {
  const ExperimentFile ex = read_experiment_file(a.experiment);
  std::optional<tracker::CameraCalibration> cal;
  if (!a.calibration.empty()) cal = read_calibration(a.calibration);
  const TrackTable table = read_track_csv(a.track);
  const FitRun f = fit_track(ex, table, cal, a);
  const std::string json = f.json.dump(2) + "\n";
  if (!a.trace.empty()) {
    AtomicFile t(a.trace);
    write_trace(t.stream(), f);
    t.commit();
  }
  if (a.output.empty()) {
    std::cout << json;
  } else {
    write_file_atomically(a.output, json);
  }
  const identify::FitSummary& s = f.summary;
  for (const identify::Warning& w : s.warnings)
    if (w.severity == identify::Severity::kWarning) std::cerr << "flexid fit: warning: " << w.text << std::endl;
  std::cerr << "flexid fit: E " << with_uncertainty(s.youngs_modulus_pa, s.youngs_modulus_std_pa, 1e9, "GPa")
            << ", alpha " << with_uncertainty(s.alpha_per_s, s.alpha_std_per_s, 1.0, "1/s")
            << (s.uncertainty.empty()                  ? " (white-noise standard errors only)"
                : s.uncertainty.not_included.empty() ? " (total uncertainty)"
                                                       : " (total uncertainty; " +
                                                             std::to_string(s.uncertainty.not_included.size()) +
                                                             " source(s) not included, see FIT.json)")
            << ", " << s.iterations
            << " iterations, "
            << s.seconds_total << " s" << (a.output.empty() ? "" : "; wrote " + a.output) << std::endl;
  if (!s.trusted()) throw UntrustedResult(identify::untrusted_reason(s.warnings));
}

Verb add_fit(CLI::App& app) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* cmd =
      app.add_subcommand("fit", "Fit E and alpha (Ceres) so that the simulated marker path matches the track");
  cmd->add_option("experiment", a->experiment,
                  "experiment.yaml, beam or plate (E is the starting value; optional fit: section)")
      ->required();
  cmd->add_option("track", a->track,
                  "TRACK.csv (x_m, y_m, and z_m for a plate when present; quality-0 frames are left out)")
      ->required();
  cmd->add_option("--calibration", a->calibration,
                  "calibration.yaml: with one perspective camera (cameras:) the fit compares its pixels u_px, v_px");
  cmd->add_option("-o,--output", a->output, "FIT.json; default: stdout");
  cmd->add_option("--trace", a->trace,
                  "TRACE.csv: t_s,x_m,y_m,x_fit_m,y_fit_m (+ z_m,z_fit_m for a plate, + u_px,v_px,u_fit_px,v_fit_px "
                  "through a camera)");
  for (const std::string& option : fit_unknown_options()) {
    std::string flag = "--fit-" + option, help = "also fit";
    std::replace(flag.begin(), flag.end(), '_', '-');
    for (const identify::FitUnknownInfo& u : identify::fit_unknown_table())
      if (option == u.option) help += std::string(" ") + u.name;
    cmd->add_flag_callback(flag, [a, option] { a->fit_unknowns.insert(option); }, help);
  }
  cmd->add_option("--time-shift", a->initial_time_shift_s, "starting (or, without --fit-time-shift, fixed) t0 [s]")
      ->check(check::finite());
  cmd->add_option("--max-time-shift", a->max_time_shift_s, "|t0| bound and lag-search range [s] (default 0.5)")
      ->check(check::non_negative());
  cmd->add_option("--loss", a->loss, "squared (default), huber or cauchy");
  cmd->add_option("--loss-scale", a->loss_scale_m, "robust loss scale [m] (default 1e-3)")->check(check::positive());
  cmd->add_option("--max-iterations", a->max_iterations, "Ceres iterations (default 50)")->check(check::whole_at_least(1));
  cmd->add_option("--window", a->window,
                  "T0,T1: fit only the frames with T0 <= t_s <= T1 [s]; the experiment's release (t = 0) is at T0");
  cmd->add_flag("--no-estimates", a->no_estimates, "skip the period / lag / decay starting-value estimates");
  add_uncertainty_option(cmd, &a->uncertainty);
  cmd->add_flag("-v,--verbose", a->verbose, "Ceres's iteration log on stdout");
  return {cmd, [a] { run_fit(*a); }};
}

}  // namespace flexid::app
