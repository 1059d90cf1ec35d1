#include "identify_budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <optional>
#include <variant>

#include "flexid/identify/amplitude_shift.h"
#include "flexid/identify/finer_mesh.h"
#include "flexid/identify/mode_budget.h"
#include "flexid/identify/modulus_estimates.h"
#include "flexid/identify/youngs_modulus.h"
#include "uncertainty_json.h"

namespace flexid::app {

namespace {
using identify::Severity;
using identify::UncertaintyBudget;

/// E by every method; a beam whose gravity-aware method fails falls back to the formulas.
std::vector<identify::ModulusEstimate> estimates(const ExperimentFile& ex, double f1, const UncertaintyBudget& fb,
                                                 std::vector<identify::Warning>* warnings) {
  try {
    return identify::youngs_modulus_estimates(ex.experiment, f1, fb, ex.tolerances);
  } catch (const std::exception& e) {
    if (ex.is_plate()) {
      warnings->push_back({"modulus_failed", Severity::kWarning,
                           std::string("the plate's Young's modulus failed (") + e.what() + ")", "youngs_modulus_pa"});
      return {};
    }
    warnings->push_back({"modulus_failed", Severity::kWarning,
                         std::string("gravity-aware Young's modulus failed (") + e.what() +
                             "); the formula estimates are reported",
                         "youngs_modulus_pa"});
    ancf::BeamExperiment no_g = std::get<ancf::BeamExperiment>(ex.experiment);
    no_g.structure.gravity_m_s2.setZero();
    return identify::youngs_modulus_estimates(no_g.structure, f1, fb, ex.tolerances);
  }
}

/// Mode 1's amplitude shift when the experiment is a beam and the signal a world coordinate.
std::optional<identify::AmplitudeShift> shift_of(const identify::Identification& r, const std::string& signal,
                                                 const ExperimentFile& ex, double E,
                                                 const identify::IdentifyOptions& options, IdentifyBudgets* out) {
  const int axis = signal == "x_m" ? 0 : signal == "y_m" ? 1 : -1;
  if (ex.is_plate()) {
    out->not_included.push_back("mode 1's amplitude shift (estimated on the beam's model only)");
    return std::nullopt;
  }
  if (axis < 0) {
    out->not_included.push_back("mode 1's amplitude shift (estimated for the signals x_m and y_m only)");
    return std::nullopt;
  }
  try {
    return identify::amplitude_shift(std::get<ancf::BeamExperiment>(ex.experiment), E, r.modes.front().fit,
                                     r.duration_s, r.sample_rate_hz, axis, options);
  } catch (const std::exception& e) {
    out->warnings.push_back({"amplitude_shift_failed", Severity::kWarning,
                             std::string("the amplitude's shift of f1 and zeta1 could not be estimated (") + e.what() +
                                 "); the budget leaves it out",
                             "modes[0]"});
    out->not_included.push_back("mode 1's amplitude shift (its simulation failed)");
    return std::nullopt;
  }
}

// The mesh whose discretisation error would be `ratio` times smaller.
std::string finer_mesh(const ExperimentFile& ex, double ratio) {
  return std::visit([ratio](const auto& e) { return identify::finer_mesh(e.structure, ratio); }, ex.experiment);
}

/// A warning when the best estimate's discretisation component exceeds its statistical one, with
/// the mesh that would bring it below (the coarse mesh's error is ~4/3 of the shift to twice as fine).
void warn_discretisation(const ExperimentFile& ex, const identify::ModulusEstimate& best,
                         std::vector<identify::Warning>* warnings) {
  const identify::UncertaintyComponent* d = best.budget.find("discretisation");
  const identify::UncertaintyComponent* st = best.budget.find("statistical");
  if (!d || !st || !(std::abs(d->std[0]) > std::abs(st->std[0]))) return;
  const double ratio = std::abs(d->std[0]) * 4.0 / 3.0 / std::abs(st->std[0]);
  char text[256];
  std::snprintf(text, sizeof text,
                "the mesh's discretisation moves Young's modulus (%s) more than its statistical uncertainty "
                "(%.3g vs %.3g Pa); a mesh of about %s would make it smaller",
                best.method.c_str(), std::abs(d->std[0]), std::abs(st->std[0]),
                finer_mesh(ex, std::max(ratio, 4.0)).c_str());
  warnings->push_back({"discretisation", Severity::kWarning, text, "youngs_modulus_pa"});
}

UncertaintyBudget f_only(const UncertaintyBudget& mode) {
  UncertaintyBudget b = mode;
  b.parameters = {"f_hz"};
  b.white_noise_std = mode.white_noise_std.head(1);
  for (auto& c : b.components) c.std = c.std.head(1).eval();
  b.statistical_covariance.resize(0, 0);
  return b;
}
}  // namespace

IdentifyBudgets identify_budgets(const identify::Identification& r, const std::string& signal, const ExperimentFile* ex,
                                 const identify::IdentifyOptions& options) {
  IdentifyBudgets out;
  const identify::SpecTolerances tol = ex ? ex->tolerances : identify::SpecTolerances{};
  for (const identify::ModeReport& m : r.modes) out.modes.push_back(identify::mode_budget(m.fit, tol));
  out.not_included = {"the peak decrement's and the sliding windows' standard errors (white noise)"};
  if (!ex || r.modes.empty()) {
    out.not_included.push_back("mode 1's amplitude shift (needs --experiment)");
    return out;
  }
  const double f1 = r.modes.front().fit.f_hz;
  // The best E alone (no input's sensitivity) for the model the shift is simulated on; once more at
  // the E of the linear f1 the shift implies when it matters (a large decay's own E is biased, and
  // the sag that makes the nonlinearity depends on E); then every estimate with the whole budget.
  ExperimentFile exact = *ex;
  exact.tolerances = identify::SpecTolerances::exact();
  std::vector<identify::Warning> ignored;
  std::vector<identify::ModulusEstimate> first;
  if (ex->is_plate())
    out.not_included.push_back("mode 1's amplitude shift (estimated on the beam's model only)");
  else
    first = estimates(exact, f1, identify::frequency_budget(0.0), &ignored);
  std::optional<identify::AmplitudeShift> shift;
  if (!first.empty()) shift = shift_of(r, signal, *ex, first.back().youngs_modulus_pa, options, &out);
  if (shift && std::abs(shift->f_shift_hz) > 3 * r.modes.front().fit.f_std_robust_hz) {
    const auto corrected = estimates(exact, f1 - shift->f_shift_hz, identify::frequency_budget(0.0), &ignored);
    IdentifyBudgets scratch;
    if (!corrected.empty())
      if (auto again = shift_of(r, signal, *ex, corrected.back().youngs_modulus_pa, options, &scratch)) shift = again;
  }
  if (shift) out.modes.front() = identify::mode_budget(r.modes.front().fit, tol, &*shift);
  out.estimates = estimates(*ex, f1, f_only(out.modes.front()), &out.warnings);
  if (!out.estimates.empty()) warn_discretisation(*ex, out.estimates.back(), &out.warnings);
  return out;
}

identify::FittedMode with_totals(const identify::FittedMode& mode, const UncertaintyBudget& b) {
  identify::FittedMode m = mode;
  const Eigen::VectorXd t = b.total();
  m.f_std_hz = t[0];
  m.omega_std_rad_s = 2 * M_PI * t[0];
  m.zeta_std = t[1];
  // delta = 2 pi zeta / sqrt(1 - zeta^2), sigma = zeta omega_n.
  m.log_decrement_std = 2 * M_PI * t[1] / std::pow(1 - m.zeta * m.zeta, 1.5);
  m.sigma_std_per_s = std::hypot(m.omega_rad_s * t[1], m.zeta * m.omega_std_rad_s);
  return m;
}

void add_identify_uncertainty(const IdentifyBudgets& b, int bandwidth_blocks, nlohmann::json* j) {
  // One budget over every reported value: components matched by name, zero where one does not apply.
  UncertaintyBudget all;
  std::vector<std::pair<const UncertaintyBudget*, std::string>> parts;
  for (size_t k = 0; k < b.modes.size(); ++k) parts.push_back({&b.modes[k], "modes[" + std::to_string(k) + "]."});
  if (!b.estimates.empty()) parts.push_back({&b.estimates.back().budget, ""});
  for (const auto& [budget, prefix] : parts)
    for (const std::string& p : budget->parameters) all.parameters.push_back(prefix + p);
  const Eigen::Index n = static_cast<Eigen::Index>(all.parameters.size());
  all.white_noise_std = Eigen::VectorXd::Zero(n);
  Eigen::Index at = 0;
  for (const auto& [budget, prefix] : parts) {
    const Eigen::Index m = static_cast<Eigen::Index>(budget->parameters.size());
    if (budget->white_noise_std.size() == m) all.white_noise_std.segment(at, m) = budget->white_noise_std;
    for (const identify::UncertaintyComponent& c : budget->components) {
      identify::UncertaintyComponent* row = nullptr;
      for (auto& r : all.components)
        if (r.name == c.name) row = &r;
      if (!row) {
        all.components.push_back(c);
        row = &all.components.back();
        row->std = Eigen::VectorXd::Zero(n);
      }
      row->std.segment(at, m) = c.std;
    }
    at += m;
  }
  all.bandwidth = bandwidth_blocks;
  all.not_included = b.not_included;
  for (const auto& e : b.estimates)
    for (const std::string& s : e.budget.not_included)
      if (std::find(all.not_included.begin(), all.not_included.end(), s) == all.not_included.end())
        all.not_included.push_back(s);
  add_uncertainty(all, j);
  (*j)["uncertainty_method"]["statistical"] =
      "Newey-West (Bartlett kernel) covariance of the damped-sinusoid fit on its block means, their AR(1) part "
      "moved into the Jacobian first; bandwidth in blocks";
}

nlohmann::json estimate_uncertainty_json(const identify::ModulusEstimate& e) {
  nlohmann::json j;
  add_uncertainty(e.budget, &j);
  return j.contains("uncertainty") ? j["uncertainty"]["youngs_modulus_pa"] : nlohmann::json();
}

}  // namespace flexid::app
