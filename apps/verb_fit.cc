// flexid fit EXP.yaml TRACK.csv [-o FIT.json] [--trace TRACE.csv]: the Ceres fit of identify/fit.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "experiment_yaml.h"
#include "fit_yaml.h"
#include "flexid/identify/fit.h"
#include "input_error.h"
#include "plate_yaml.h"
#include "track_csv.h"
#include "verb_fit.h"
#include "verbs.h"

namespace flexid::app {

namespace {

// with_z: also z_m (a plate's track from a 3D source); a frame with an empty z_m cell is left out
// like one without x_m or y_m.
identify::MeasuredPath measured_path(const TrackTable& t, bool with_z) {
  const auto& x = t.column("x_m");
  const auto& y = t.column("y_m");
  const auto& q = t.column("quality");
  const auto& ts = t.column("t_s");
  const std::vector<double>* z = with_z ? &t.column("z_m") : nullptr;
  identify::MeasuredPath m;
  for (size_t i = 0; i < t.rows(); ++i) {
    if (!(q[i] > 0.0) || std::isnan(x[i]) || std::isnan(y[i]) || (z && std::isnan((*z)[i]))) continue;
    m.t_s.push_back(ts[i]);
    m.x_m.push_back(x[i]);
    m.y_m.push_back(y[i]);
    if (z) m.z_m.push_back((*z)[i]);
  }
  if (m.size() == 0)
    throw InputError(t.file, std::string("no frame with quality > 0 and x_m, y_m") + (z ? ", z_m" : "") +
                                 " (was the track made with a calibration?)");
  return m;
}

// NaN (an undetermined std) is written as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json fit_json(const identify::FitSummary& s, size_t samples, const char* model) {
  nlohmann::json j;
  j["youngs_modulus_pa"] = number(s.youngs_modulus_pa);
  j["youngs_modulus_std_pa"] = number(s.youngs_modulus_std_pa);
  j["alpha_per_s"] = number(s.alpha_per_s);
  j["alpha_std_per_s"] = number(s.alpha_std_per_s);
  j["time_shift_s"] = number(s.time_shift_s);
  j["rms_residual_m"] = number(s.rms_residual_m);
  j["iterations"] = s.iterations;
  j["converged"] = s.converged;
  // Extras.
  const char* std_key[][2] = {{"beta_s", "beta_std_s"},
                              {"time_shift_s", "time_shift_std_s"},
                              {"rotation_rad", "rotation_std_rad"},
                              {"offset_x_m", "offset_x_std_m"},
                              {"offset_y_m", "offset_y_std_m"},
                              {"tip_mass_kg", "tip_mass_std_kg"}};
  for (const auto& k : std_key) {
    if (const identify::FitParameter* p = s.find(k[0])) {
      j[k[0]] = number(p->value);
      j[k[1]] = number(p->std);
    }
  }
  j["correlation_youngs_modulus_alpha"] = number(s.correlation_e_alpha);
  j["termination"] = s.termination;
  if (!s.warning.empty()) j["warning"] = s.warning;
  j["model"] = model;
  j["dimensions"] = s.dimensions;
  j["samples"] = samples;
  j["residuals"] = s.residuals;
  j["residual_std_m"] = number(s.residual_std_m);
  j["reciprocal_condition"] = number(s.reciprocal_condition);
  nlohmann::json params = nlohmann::json::array();
  for (const identify::FitParameter& p : s.parameters)
    params.push_back({{"name", p.name}, {"start", number(p.start)}, {"initial", number(p.initial)},
                      {"value", number(p.value)}, {"std", number(p.std)}});
  j["parameters"] = params;
  nlohmann::json cov = nlohmann::json::array();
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
  j["report"] = s.brief_report();
  return j;
}

// A 3D fit appends z_m,z_fit_m (the 2D columns keep their places).
void write_trace(std::ostream& out, const identify::MeasuredPath& m, const identify::FitSummary& s) {
  const bool z = s.dimensions == 3;
  out << "t_s,x_m,y_m,x_fit_m,y_fit_m" << (z ? ",z_m,z_fit_m" : "") << "\n";
  char line[260];
  for (size_t k = 0; k < m.size(); ++k) {
    std::snprintf(line, sizeof line, "%.6f,%.9e,%.9e,%.9e,%.9e", m.t_s[k], m.x_m[k], m.y_m[k], s.x_fit_m[k],
                  s.y_fit_m[k]);
    out << line;
    if (z) {
      std::snprintf(line, sizeof line, ",%.9e,%.9e", m.z_m[k], s.z_fit_m[k]);
      out << line;
    }
    out << "\n";
  }
}

}  // namespace

void run_fit(const FitArgs& a) {
  // A plate experiment (a `plate:` section) is fitted in 3D when the track has z_m.
  const bool plate = is_plate_experiment(a.experiment);
  std::unique_ptr<ancf::CantileverExperiment> beam_ex;
  std::unique_ptr<ancf::PlateExperiment> plate_ex;
  if (plate) {
    plate_ex = std::make_unique<ancf::PlateExperiment>(read_plate_experiment(a.experiment));
  } else {
    beam_ex = std::make_unique<ancf::CantileverExperiment>(read_experiment(a.experiment));
  }
  identify::FitOptions o;
  read_fit_options(a.experiment, &o);
  o.fit_beta = o.fit_beta || a.fit_beta;
  o.fit_time_shift = o.fit_time_shift || a.fit_time_shift;
  o.fit_calibration = o.fit_calibration || a.fit_calibration;
  o.fit_tip_mass = o.fit_tip_mass || a.fit_tip_mass;
  if (a.initial_time_shift_s) o.initial_time_shift_s = *a.initial_time_shift_s;
  if (a.max_time_shift_s) o.max_time_shift_s = *a.max_time_shift_s;
  if (!a.loss.empty() && !parse_loss(a.loss, &o.loss))
    throw InputError("--loss", "must be squared, huber or cauchy, not '" + a.loss + "'");
  if (a.loss_scale_m) o.loss_scale_m = *a.loss_scale_m;
  if (a.max_iterations) o.max_iterations = *a.max_iterations;
  if (a.no_estimates) o.estimate_youngs_modulus = o.estimate_alpha = o.estimate_time_shift = false;
  o.verbose = a.verbose;
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("flexid fit", e.what());
  }
  const bool has_tip_body = plate ? plate_ex->plate.tip_body.has_value() : beam_ex->beam.tip_body.has_value();
  if (o.fit_tip_mass && !has_tip_body) throw InputError(a.experiment, "--fit-tip-mass needs a tip_body");

  const TrackTable table = read_track_csv(a.track);
  // z_m is used when the column is there and has a value (an all-empty column is a 2D track).
  bool with_z = plate && table.has("z_m");
  if (with_z) {
    const std::vector<double>& z = table.column("z_m");
    with_z = std::any_of(z.begin(), z.end(), [](double v) { return !std::isnan(v); });
  }
  const identify::MeasuredPath m = measured_path(table, with_z);
  identify::FitSummary s;
  try {
    s = plate ? identify::fit_plate(*plate_ex, m, o) : identify::fit_cantilever(*beam_ex, m, o);
  } catch (const identify::FitError& e) {
    throw InputError(a.experiment, e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(a.track, e.what());
  }
  const std::string json = fit_json(s, m.size(), plate ? "plate" : "beam").dump(2) + "\n";
  if (!a.trace.empty()) {
    AtomicFile f(a.trace);
    write_trace(f.stream(), m, s);
    f.commit();
  }
  if (a.output.empty()) {
    std::cout << json;
  } else {
    write_file_atomically(a.output, json);
  }
  if (!s.warning.empty()) std::cerr << "flexid fit: warning: " << s.warning << std::endl;
  std::cerr << "flexid fit: E " << s.youngs_modulus_pa << " +- " << s.youngs_modulus_std_pa << " Pa, alpha "
            << s.alpha_per_s << " +- " << s.alpha_std_per_s << " 1/s, " << s.iterations << " iterations, "
            << s.seconds_total << " s" << (a.output.empty() ? "" : "; wrote " + a.output) << std::endl;
}

Verb add_fit(CLI::App& app) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand("fit", "Fit E and alpha (Ceres) so that the simulated marker path matches the track");
  cmd->add_option("experiment", a->experiment, "experiment.yaml, beam or plate (E is the starting value; optional fit: section)")
      ->required();
  cmd->add_option("track", a->track, "TRACK.csv (x_m, y_m, and z_m for a plate when present; quality-0 frames are left out)")->required();
  cmd->add_option("-o,--output", a->output, "FIT.json; default: stdout");
  cmd->add_option("--trace", a->trace, "TRACE.csv: t_s,x_m,y_m,x_fit_m,y_fit_m (+ z_m,z_fit_m in 3D)");
  cmd->add_flag("--fit-beta", a->fit_beta, "also fit Rayleigh beta");
  cmd->add_flag("--fit-time-shift", a->fit_time_shift, "also fit t0, the time from the release to frame 0");
  cmd->add_flag("--fit-calibration", a->fit_calibration, "also fit a small calibration rotation and offset");
  cmd->add_flag("--fit-tip-mass", a->fit_tip_mass, "also fit the tip mass");
  cmd->add_option("--time-shift", a->initial_time_shift_s, "starting (or, without --fit-time-shift, fixed) t0 [s]");
  cmd->add_option("--max-time-shift", a->max_time_shift_s, "|t0| bound and lag-search range [s] (default 0.5)");
  cmd->add_option("--loss", a->loss, "squared (default), huber or cauchy");
  cmd->add_option("--loss-scale", a->loss_scale_m, "robust loss scale [m] (default 1e-3)");
  cmd->add_option("--max-iterations", a->max_iterations, "Ceres iterations (default 50)");
  cmd->add_flag("--no-estimates", a->no_estimates, "skip the period / lag / decay starting-value estimates");
  cmd->add_flag("-v,--verbose", a->verbose, "Ceres's iteration log on stdout");
  return {cmd, [a] { run_fit(*a); }};
}

}  // namespace flexid::app
