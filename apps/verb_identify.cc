// flexid identify TRACK.csv [--signal y_m] [--experiment EXP.yaml] [-o ID.json]
#include "verb_identify.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "experiment_yaml.h"
#include "identify_budget.h"
#include "flexid/identify/free_decays.h"
#include "flexid/identify/modal_identification.h"
#include "flexid/identify/mode_budget.h"
#include "flexid/identify/plausibility.h"
#include "flexid/identify/rayleigh_estimate.h"
#include "input_error.h"
#include "track_csv.h"
#include "track_window.h"
#include "verbs.h"
#include "warnings_json.h"

namespace flexid::app {

namespace {
using nlohmann::json;

json decrement_json(const identify::DecrementResult& d) {
  json j;
  j["method"] = "half-cycle peaks (sub-sample parabola) of this mode alone (line and other fitted modes subtracted); "
                "weighted regression of ln|A_n| on t_n";
  j["peaks"] = d.peaks;
  j["log_decrement"] = d.log_decrement;
  j["log_decrement_std"] = d.log_decrement_std;
  j["zeta"] = d.zeta;
  j["zeta_std"] = d.zeta_std;
  j["zeta_small_damping"] = d.zeta_small_damping;
  j["zeta_paper_printed_form"] = d.zeta_paper_printed;
  j["log_decrement_two_peaks_eq5"] = d.log_decrement_two_peaks;
  j["zeta_plate_formula"] = d.zeta_plate_formula;
  json c = {{"t_s", json::array()}, {"amplitude", json::array()}, {"log_decrement", json::array()}, {"f_hz", json::array()}};
  for (const auto& x : d.cycles) {
    c["t_s"].push_back(x.t_s);
    c["amplitude"].push_back(x.amplitude);
    c["log_decrement"].push_back(x.log_decrement);
    c["f_hz"].push_back(x.f_hz);
  }
  j["per_cycle"] = c;
  json bands = json::array();
  for (const auto& b : d.bands)
    bands.push_back({{"amplitude_min", b.amplitude_min}, {"amplitude_max", b.amplitude_max}, {"peaks", b.peaks},
                     {"log_decrement", b.log_decrement}, {"log_decrement_std", b.log_decrement_std},
                     {"zeta", b.zeta}, {"zeta_std", b.zeta_std}, {"f_hz", b.f_hz}, {"f_std_hz", b.f_std_hz}});
  j["amplitude_bands"] = bands;
  json w = {{"cycles_per_window", d.cycles_per_window}, {"t_s", json::array()}, {"amplitude", json::array()},
            {"zeta", json::array()}, {"zeta_std", json::array()}, {"log_decrement", json::array()},
            {"log_decrement_std", json::array()}};
  for (const auto& x : d.windows) {
    w["t_s"].push_back(x.t_s);
    w["amplitude"].push_back(x.amplitude);
    w["zeta"].push_back(x.zeta);
    w["zeta_std"].push_back(x.zeta_std);
    w["log_decrement"].push_back(x.log_decrement);
    w["log_decrement_std"].push_back(x.log_decrement_std);
  }
  j["sliding_windows"] = w;
  return j;
}

json rayleigh_json(const std::vector<identify::ModeReport>& modes) {
  const std::optional<identify::RayleighEstimate> r = identify::rayleigh_estimate(modes);
  if (!r) return nullptr;
  return {{"alpha_per_s", r->alpha_per_s}, {"beta_s", r->beta_s}, {"alpha_std_per_s", r->alpha_std_per_s},
          {"beta_std_s", r->beta_std_s}, {"method", r->method}, {"f_hz", r->f_hz}};
}

json modes_json(const std::vector<identify::ModeReport>& all) {
  json modes = json::array();
  for (const auto& m : all) {
    const auto& f = m.fit;
    json mj = {{"f_hz", f.f_hz}, {"omega_rad_s", f.omega_rad_s}, {"zeta", f.zeta}, {"log_decrement", f.log_decrement},
               {"f_std_hz", f.f_std_hz}, {"omega_std_rad_s", f.omega_std_rad_s}, {"zeta_std", f.zeta_std},
               {"log_decrement_std", f.log_decrement_std}, {"f_damped_hz", f.f_damped_hz},
               {"decay_rate_per_s", f.sigma_per_s}, {"decay_rate_std_per_s", f.sigma_std_per_s},
               {"amplitude", f.amplitude}, {"amplitude_std", f.amplitude_std},
               {"spectral_peak_hz", m.spectral_f_hz}, {"spectral_peak_above_floor_db", m.spectral_peak_db},
               {"possible_harmonic", m.possible_harmonic}};
    if (m.possible_harmonic) {
      mj["harmonic_of"] = 1;
      mj["harmonic_order"] = m.harmonic_order;
    }
    if (m.has_decrement) mj["peak_decrement"] = decrement_json(m.decrement);
    modes.push_back(mj);
  }
  return modes;
}

using identify::Severity;
using identify::Warning;

// The warnings about E: a failed method, the large-amplitude bias of a linear estimate, an absurd value.
void warn_modulus(const std::vector<Warning>& mode_warnings, double e_pa, const std::string& method,
                  std::vector<Warning>* warnings) {
  for (const Warning& w : mode_warnings)
    if (w.code == "large_amplitude" && w.concerns == "modes[0]")
      warnings->push_back({"large_amplitude", Severity::kWarning,
                           "E from f1 (" + method + ") assumes small vibrations, which this decay is not: "
                           "biased; the fit (flexid fit) uses the nonlinear model",
                           "youngs_modulus_pa"});
  if (auto w = identify::implausible_modulus(e_pa, "identify (" + method + ")")) warnings->push_back(*w);
}

// E by every method that applies to the experiment, each with its budget (identify_budget.h).
void add_modulus(const ExperimentFile& ex, const std::vector<identify::ModulusEstimate>& est, json* j,
                 std::vector<Warning>* warnings) {
  if (est.empty()) return;
  json ej = json::array();
  for (const auto& e : est)
    ej.push_back({{"method", e.method}, {"description", e.description}, {"youngs_modulus_pa", e.youngs_modulus_pa},
                  {"std_pa", e.std_pa}, {"std_from_frequency_pa", e.std_from_frequency_pa},
                  {"std_from_geometry_pa", e.std_from_geometry_pa}, {"uncertainty", estimate_uncertainty_json(e)}});
  const identify::ModulusEstimate& best = est.back();  // gravity-aware when there is gravity
  (*j)["youngs_modulus_pa"] = best.youngs_modulus_pa;
  (*j)["youngs_modulus_std_pa"] = best.std_pa;
  (*j)["youngs_modulus_method"] = best.method;
  (*j)["youngs_modulus_estimates"] = ej;
  warn_modulus(*warnings, best.youngs_modulus_pa, best.method, warnings);
  if (!ex.is_plate()) {
    // The tolerances E's standard error used, resolved: the given ones and the defaults.
    json tol = json::object(), defaults = json::array();
    const auto& beam = std::get<ancf::BeamExperiment>(ex.experiment).structure;
    for (const identify::InputTolerance& t : identify::spec_input_tolerances(beam, ex.tolerances)) {
      tol[t.name] = t.std;
      if (t.defaulted) defaults.push_back(t.name);
    }
    (*j)["tolerances"] = tol;
    (*j)["tolerance_defaults"] = defaults;
  }
}

identify::Signal slice(const identify::Signal& s, const identify::FreeDecay& d) {
  const auto a = static_cast<long>(d.first), b = static_cast<long>(d.first + d.count);
  return {{s.t_s.begin() + a, s.t_s.begin() + b}, {s.value.begin() + a, s.value.begin() + b},
          {s.frame.begin() + a, s.frame.begin() + b}};
}

// Each free decay with its own modes (the headline's are the result's; the others identified alone).
json segments_json(const identify::FreeDecays& decays, size_t headline, const identify::Signal& sig,
                   const identify::IdentifyOptions& opt, const identify::Identification& head,
                   const identify::SpecTolerances& tolerances) {
  json out = json::array();
  for (size_t k = 0; k < decays.decays.size(); ++k) {
    const identify::FreeDecay& d = decays.decays[k];
    json sj = {{"start_s", d.start_s}, {"end_s", d.end_s}, {"start", d.start}, {"end", d.end},
               {"samples", d.count}, {"headline", k == headline}};
    identify::Identification r;
    try {
      r = k == headline ? head : identify::Identifier(opt).identify(slice(sig, d));
    } catch (const std::invalid_argument& e) {
      sj["error"] = e.what();
    }
    json modes = json::array();
    for (const auto& m : r.modes) {
      // The headline's modes carry their totals already (with mode 1's amplitude shift).
      const identify::FittedMode t = k == headline ? m.fit : with_totals(m.fit, identify::mode_budget(m.fit, tolerances));
      modes.push_back({{"f_hz", t.f_hz}, {"f_std_hz", t.f_std_hz}, {"zeta", t.zeta}, {"zeta_std", t.zeta_std},
                       {"possible_harmonic", m.possible_harmonic}});
    }
    sj["modes"] = modes;
    out.push_back(sj);
  }
  return out;
}

// The free decays of the signal, and the part identify analyses: the longest of them.
struct Decays {
  identify::FreeDecays found;
  size_t headline = 0;
  bool cut = false;  ///< the headline is not the whole record
};
Decays free_decays(const identify::Signal& sig, bool find) {
  Decays d;
  d.found.decays.push_back({0, sig.value.size(), sig.t_s.front(), sig.t_s.back(), "record start", "record end"});
  if (!find || sig.value.size() < 16) return d;
  try {
    d.found = identify::find_free_decays(sig);
  } catch (const std::invalid_argument&) {
    return d;  // identify itself says what is wrong with the signal
  }
  d.headline = d.found.longest();
  const identify::FreeDecay& h = d.found.decays[d.headline];
  d.cut = h.first > 0 || h.count < sig.value.size();
  return d;
}

void warn_decays(const Decays& d, std::vector<Warning>* warnings) {
  if (!d.cut && d.found.decays.size() == 1) return;
  const identify::FreeDecay& h = d.found.decays[d.headline];
  std::ostringstream s;
  s << "the record holds " << d.found.decays.size() << " free decay(s) (ID.json segments); the result is of the "
    << "longest, " << h.start_s << " s (" << h.start << ") to " << h.end_s << " s (" << h.end
    << "); --window T0,T1 chooses another";
  warnings->push_back({"free_decays", Severity::kWarning, s.str(), ""});
}

}  // namespace

IdentifyResult identify_track(const TrackTable& table, const std::string& signal, const ExperimentFile* ex,
                              bool find_decays) {
  const Samples smp = valid_samples(table, signal);
  if (smp.t_s.empty())
    throw InputError(table.file, no_samples_message(table, signal));
  identify::IdentifyOptions opt;
  if (ex) opt.reference_length_m = std::visit([](const auto& e) { return e.structure.length_m; }, ex->experiment);
  identify::Identifier id(opt);
  const identify::Signal sig{smp.t_s, smp.value, smp.frame};
  const Decays decays = free_decays(sig, find_decays);
  identify::Identification r;
  try {
    r = id.identify(decays.cut ? slice(sig, decays.found.decays[decays.headline]) : sig);
  } catch (const std::invalid_argument& e) {
    throw InputError(table.file, "'" + signal + "': " + e.what());
  }
  IdentifyBudgets budgets = identify_budgets(r, signal, ex, opt);
  for (size_t k = 0; k < r.modes.size(); ++k) r.modes[k].fit = with_totals(r.modes[k].fit, budgets.modes[k]);
  IdentifyResult out;
  json& j = out.json;
  j["signal"] = signal;
  j["samples"] = r.samples;
  j["sample_rate_hz"] = r.sample_rate_hz;
  j["duration_s"] = r.duration_s;
  j["modes"] = modes_json(r.modes);
  j["method"] = {
      {"spectrum", "FFTW r2c, least-squares line removed, Hann window, zero padding to a power of 2 >= 2 N, "
                   "log-parabolic sub-bin peak; peaks 20 dB above the median (noise floor): start values"},
      {"modes", "Ceres least squares of offset + trend + sum of damped sinusoids on block means of " +
                    std::to_string(r.fit.block_length) + " frames; standard uncertainties: the budget's totals (uncertainty)"},
      {"zeta_relation", "exact: zeta = delta / sqrt(4 pi^2 + delta^2) = sigma / omega_n"},
      {"f_hz", "undamped natural frequency omega_n / 2 pi (f_damped_hz = omega_d / 2 pi)"}};
  j["fit"] = {{"offset", r.fit.offset}, {"slope_per_s", r.fit.slope_per_s}, {"t_ref_s", r.fit.t_ref_s},
              {"noise_std", r.fit.noise_std}, {"block_length", r.fit.block_length}, {"blocks", r.fit.blocks},
              {"iterations", r.fit.iterations}, {"converged", r.fit.converged}};
  j["gaps"] = {{"missing_frames", r.gaps.missing_frames}, {"segments", r.gaps.segments},
               {"skipped_frames", smp.skipped_frames}, {"repeated_frames", smp.repeated_frames}, {"spectrum_first_frame", r.gaps.spectrum_first_frame},
               {"spectrum_samples", r.gaps.spectrum_samples}, {"method", r.gaps.method}};
  j["spectrum_bin_hz"] = r.spectrum_bin_hz;
  j["segments"] = segments_json(decays.found, decays.headline, sig, opt, r,
                                ex ? ex->tolerances : identify::SpecTolerances{});
  j["noise_std"] = decays.found.noise_std;
  out.warnings = r.warnings;
  warn_decays(decays, &out.warnings);
  out.warnings.insert(out.warnings.end(), budgets.warnings.begin(), budgets.warnings.end());
  if (ex) add_modulus(*ex, budgets.estimates, &j, &out.warnings);
  add_identify_uncertainty(budgets, r.fit.robust_bandwidth, &j);
  const json ray = rayleigh_json(r.modes);
  if (!ray.is_null()) j["rayleigh"] = ray;
  add_warnings(out.warnings, &j);
  std::ostringstream line;
  line << r.modes.size() << " peak(s)";
  for (const auto& m : r.modes) {
    line << " " << m.fit.f_hz << " Hz (zeta " << m.fit.zeta << ")";
    if (m.possible_harmonic) line << " [" << m.harmonic_order << " x f1: harmonic?]";
  }
  for (const auto& w : out.warnings)
    if (w.severity == Severity::kWarning) line << "; warning: " << w.text;
  out.summary = line.str();
  return out;
}

void run_identify(const IdentifyArgs& a) {
  std::optional<TimeWindow> window;
  if (!a.window.empty()) window = parse_time_window(a.window);
  TrackTable table = read_track_csv(a.track);
  if (window) table = window_rows(table, *window);
  std::optional<ExperimentFile> ex;
  if (!a.experiment.empty()) ex = read_experiment_file(a.experiment);
  IdentifyResult r = identify_track(table, a.signal, ex ? &*ex : nullptr, !window);
  if (window) r.json["window"] = {{"t0_s", window->t0_s}, {"t1_s", window->t1_s}};
  const std::string text = r.json.dump(1) + "\n";
  if (a.output.empty()) {
    std::cout << text;
  } else {
    write_file_atomically(a.output, text);
  }
  std::cerr << "flexid identify: " << r.summary << (a.output.empty() ? "" : "; wrote " + a.output) << std::endl;
  if (!r.trusted()) throw UntrustedResult(identify::untrusted_reason(r.warnings));
}

Verb add_identify(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand("identify", "Natural frequencies, damping, Young's modulus and Rayleigh constants from a track");
  cmd->add_option("track", args->track, "TRACK.csv")->required();
  cmd->add_option("--signal", args->signal, "the column to analyse (default y_m)");
  cmd->add_option("--experiment", args->experiment, "experiment.yaml: gives E (beam: three ways; plate: ANCF with and without gravity) and the length");
  cmd->add_option("-o,--output", args->output, "ID.json; default: stdout");
  cmd->add_option("--window", args->window, "T0,T1: only the frames with T0 <= t_s <= T1 [s] (e.g. the free decay)");
  return {cmd, [args] { run_identify(*args); }};
}

}  // namespace flexid::app
