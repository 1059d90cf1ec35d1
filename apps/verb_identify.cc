// flexid identify TRACK.csv [--signal y_m] [--experiment EXP.yaml] [-o ID.json]
#include "verb_identify.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "experiment_tolerances.h"
#include "experiment_yaml.h"
#include "flexid/identify/material.h"
#include "flexid/identify/modal_identification.h"
#include "flexid/identify/plate_modulus.h"
#include "flexid/identify/youngs_modulus.h"
#include "input_error.h"
#include "plate_yaml.h"
#include "track_csv.h"
#include "verbs.h"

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
  return j;
}

/// Rayleigh constants with standard errors propagated (central differences) from the modes'.
json rayleigh_json(const std::vector<identify::ModeReport>& all) {
  // Modes flagged as possible harmonics of mode 1 are not structural modes: left out.
  std::vector<identify::ModeReport> modes;
  for (const auto& m : all)
    if (!m.possible_harmonic) modes.push_back(m);
  json j;
  if (modes.size() >= 2) {
    const auto &a = modes[0].fit, &b = modes[1].fit;
    auto f = [](const std::vector<double>& x) { return identify::rayleigh_from_two_modes(x[0], x[1], x[2], x[3]); };
    const std::vector<double> x0 = {a.omega_rad_s, a.zeta, b.omega_rad_s, b.zeta};
    const std::vector<double> sd = {a.omega_std_rad_s, a.zeta_std, b.omega_std_rad_s, b.zeta_std};
    const identify::Rayleigh r = f(x0);
    double va = 0, vb = 0;
    for (size_t i = 0; i < 4; ++i) {
      if (!(sd[i] > 0)) continue;
      std::vector<double> p = x0, m = x0;
      p[i] += sd[i];
      m[i] -= sd[i];
      const identify::Rayleigh rp = f(p), rm = f(m);
      va += std::pow(0.5 * (rp.alpha_per_s - rm.alpha_per_s), 2);
      vb += std::pow(0.5 * (rp.beta_s - rm.beta_s), 2);
    }
    j = {{"alpha_per_s", r.alpha_per_s}, {"beta_s", r.beta_s}, {"alpha_std_per_s", std::sqrt(va)},
         {"beta_std_s", std::sqrt(vb)},
         {"method", "eq. (4) from the two lowest modes that are not possible harmonics (omega_n, zeta of the fit)"},
         {"f_hz", {a.f_hz, b.f_hz}}};
  } else if (modes.size() == 1) {
    const auto& a = modes[0].fit;
    const identify::Rayleigh r = identify::rayleigh_from_one_mode(a.omega_rad_s, a.zeta);
    j = {{"alpha_per_s", r.alpha_per_s}, {"beta_s", 0.0},
         {"alpha_std_per_s", 2 * std::hypot(a.zeta * a.omega_std_rad_s, a.omega_rad_s * a.zeta_std)},
         {"beta_std_s", 0.0}, {"method", "mass-proportional only: alpha = 2 zeta1 omega1 (one mode)"}};
  }
  return j;
}
}  // namespace

void run_identify(const IdentifyArgs& a) {
  const TrackTable table = read_track_csv(a.track);
  const Samples smp = valid_samples(table, a.signal);
  if (smp.t_s.empty())
    throw InputError(a.track, "no valid samples of '" + a.signal + "' (every frame has quality 0 or an empty cell)");

  std::unique_ptr<ancf::CantileverExperiment> ex;
  std::unique_ptr<ancf::PlateExperiment> plate;
  identify::SpecTolerances tol;
  if (!a.experiment.empty()) {
    if (is_plate_experiment(a.experiment)) {
      plate = std::make_unique<ancf::PlateExperiment>(read_plate_experiment(a.experiment));
    } else {
      ex = std::make_unique<ancf::CantileverExperiment>(read_experiment(a.experiment));
      tol = read_experiment_tolerances(a.experiment);
    }
  }

  identify::IdentifyOptions opt;
  if (ex) opt.reference_length_m = ex->beam.length_m;
  if (plate) opt.reference_length_m = plate->plate.length_m;
  identify::Identifier id(opt);
  identify::Signal sig{smp.t_s, smp.value, smp.frame};
  identify::Identification r;
  try {
    r = id.identify(sig);
  } catch (const std::invalid_argument& e) {
    throw InputError(a.track, "'" + a.signal + "': " + e.what());
  }

  json j;
  j["signal"] = a.signal;
  j["samples"] = r.samples;
  j["sample_rate_hz"] = r.sample_rate_hz;
  j["duration_s"] = r.duration_s;
  json modes = json::array();
  for (const auto& m : r.modes) {
    const auto& f = m.fit;
    json mj = {{"f_hz", f.f_hz}, {"omega_rad_s", f.omega_rad_s}, {"zeta", f.zeta}, {"log_decrement", f.log_decrement},
               {"f_std_hz", f.f_std_hz}, {"omega_std_rad_s", f.omega_std_rad_s}, {"zeta_std", f.zeta_std},
               {"log_decrement_std", f.log_decrement_std}, {"f_damped_hz", f.f_damped_hz},
               {"decay_rate_per_s", f.sigma_per_s}, {"decay_rate_std_per_s", f.sigma_std_per_s},
               {"amplitude", f.amplitude}, {"amplitude_std", f.amplitude_std},
               {"spectral_peak_hz", m.spectral_f_hz}, {"spectral_peak_above_floor_db", m.spectral_peak_db},
               {"possible_harmonic", m.possible_harmonic}};
    if (m.has_decrement) mj["peak_decrement"] = decrement_json(m.decrement);
    modes.push_back(mj);
  }
  j["modes"] = modes;
  j["method"] = {
      {"spectrum", "FFTW r2c, least-squares line removed, Hann window, zero padding to a power of 2 >= 2 N, "
                   "log-parabolic sub-bin peak; peaks 20 dB above the median (noise floor): start values"},
      {"modes", "Ceres least squares of offset + trend + sum of damped sinusoids on block means of " +
                    std::to_string(r.fit.block_length) + " frames; standard errors from s^2 (J^T J)^-1 (white noise)"},
      {"zeta_relation", "exact: zeta = delta / sqrt(4 pi^2 + delta^2) = sigma / omega_n"},
      {"f_hz", "undamped natural frequency omega_n / 2 pi (f_damped_hz = omega_d / 2 pi)"}};
  j["fit"] = {{"offset", r.fit.offset}, {"slope_per_s", r.fit.slope_per_s}, {"t_ref_s", r.fit.t_ref_s},
              {"noise_std", r.fit.noise_std}, {"block_length", r.fit.block_length}, {"blocks", r.fit.blocks},
              {"iterations", r.fit.iterations}, {"converged", r.fit.converged}};
  j["gaps"] = {{"missing_frames", r.gaps.missing_frames}, {"segments", r.gaps.segments},
               {"skipped_frames", smp.skipped_frames}, {"spectrum_first_frame", r.gaps.spectrum_first_frame},
               {"spectrum_samples", r.gaps.spectrum_samples}, {"method", r.gaps.method}};
  j["spectrum_bin_hz"] = r.spectrum_bin_hz;
  std::vector<std::string> warnings = r.warnings;

  if (ex && !r.modes.empty()) {
    const auto& m1 = r.modes.front().fit;
    std::vector<identify::ModulusEstimate> est;
    try {
      est = identify::youngs_modulus_estimates(ex->beam, m1.f_hz, m1.f_std_hz, tol);
    } catch (const std::exception& e) {
      warnings.push_back(std::string("gravity-aware Young's modulus failed (") + e.what() +
                         "); the formula estimates are reported");
      ancf::CantileverSpec no_g = ex->beam;
      no_g.gravity_m_s2.setZero();
      est = identify::youngs_modulus_estimates(no_g, m1.f_hz, m1.f_std_hz, tol);
    }
    json ej = json::array();
    for (const auto& e : est)
      ej.push_back({{"method", e.method}, {"description", e.description}, {"youngs_modulus_pa", e.youngs_modulus_pa},
                    {"std_pa", e.std_pa}, {"std_from_frequency_pa", e.std_from_frequency_pa},
                    {"std_from_geometry_pa", e.std_from_geometry_pa}});
    const identify::ModulusEstimate& best = est.back();  // gravity-aware when there is gravity, else the tip body's
    j["youngs_modulus_pa"] = best.youngs_modulus_pa;
    j["youngs_modulus_std_pa"] = best.std_pa;
    j["youngs_modulus_method"] = best.method;
    j["youngs_modulus_estimates"] = ej;
    j["tolerances"] = {{"length_m", tol.length_m}, {"diameter_m", tol.diameter_m}, {"width_m", tol.width_m},
                       {"thickness_m", tol.thickness_m}, {"density_kg_m3", tol.density_kg_m3},
                       {"tip_mass_kg", tol.tip_mass_kg}};
  }
  if (plate && !r.modes.empty()) {
    // The plate: E from f1 by the ANCF plate linearised about its gravity equilibrium (plate_modulus.h).
    const auto& m1 = r.modes.front().fit;
    std::vector<identify::ModulusEstimate> est;
    try {
      est = identify::plate_youngs_modulus_estimates(plate->plate, m1.f_hz, m1.f_std_hz, plate->simulation.statics);
    } catch (const std::exception& e) {
      warnings.push_back(std::string("the plate's Young's modulus failed (") + e.what() + ")");
    }
    if (!est.empty()) {
      json ej = json::array();
      for (const auto& e : est)
        ej.push_back({{"method", e.method}, {"description", e.description}, {"youngs_modulus_pa", e.youngs_modulus_pa},
                      {"std_pa", e.std_pa}, {"std_from_frequency_pa", e.std_from_frequency_pa},
                      {"std_from_geometry_pa", e.std_from_geometry_pa}});
      const identify::ModulusEstimate& best = est.back();  // gravity-aware when there is gravity
      j["youngs_modulus_pa"] = best.youngs_modulus_pa;
      j["youngs_modulus_std_pa"] = best.std_pa;
      j["youngs_modulus_method"] = best.method;
      j["youngs_modulus_estimates"] = ej;
    }
  }
  const json ray = rayleigh_json(r.modes);
  if (!ray.is_null()) j["rayleigh"] = ray;
  j["warnings"] = warnings;

  const std::string text = j.dump(1) + "\n";
  if (a.output.empty()) {
    std::cout << text;
  } else {
    write_file_atomically(a.output, text);
  }
  std::cerr << "flexid identify: " << r.modes.size() << " mode(s)";
  for (const auto& m : r.modes) std::cerr << " " << m.fit.f_hz << " Hz (zeta " << m.fit.zeta << ")";
  for (const auto& w : warnings) std::cerr << "; warning: " << w;
  std::cerr << (a.output.empty() ? "" : "; wrote " + a.output) << std::endl;
}

Verb add_identify(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand("identify", "Natural frequencies, damping, Young's modulus and Rayleigh constants from a track");
  cmd->add_option("track", args->track, "TRACK.csv")->required();
  cmd->add_option("--signal", args->signal, "the column to analyse (default y_m)");
  cmd->add_option("--experiment", args->experiment, "experiment.yaml: gives E (beam: three ways; plate: ANCF with and without gravity) and the length");
  cmd->add_option("-o,--output", args->output, "ID.json; default: stdout");
  return {cmd, [args] { run_identify(*args); }};
}

}  // namespace flexid::app
