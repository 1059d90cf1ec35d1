// The uncertainty budgets of identify's results (docs/uncertainty.md): each mode's f and zeta
// (identify/mode_budget.h), mode 1's amplitude shift on the experiment's model
// (identify/amplitude_shift.h), and each estimate of E with f1's budget carried into it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment_yaml.h"
#include "flexid/identify/modal_identification.h"
#include "flexid/identify/modulus_estimate.h"
#include "flexid/identify/uncertainty.h"
#include "flexid/identify/warning.h"

namespace flexid::app {

struct IdentifyBudgets {
  std::vector<identify::UncertaintyBudget> modes;  ///< per mode: "f_hz", "zeta"
  std::vector<identify::ModulusEstimate> estimates;  ///< with their budgets; the best last; empty without experiment
  std::vector<std::string> not_included;
  std::vector<identify::Warning> warnings;  ///< a failed E method, an amplitude shift not estimated
};

/// The budgets of r's modes and, with an experiment, of E by every method. `signal` is the track's
/// column (the amplitude shift is estimated for x_m and y_m of a beam experiment).
IdentifyBudgets identify_budgets(const identify::Identification& r, const std::string& signal, const ExperimentFile* ex,
                                 const identify::IdentifyOptions& options);

/// The mode with its standard uncertainties replaced by the budget's totals: f, omega, zeta, and
/// through zeta the log decrement and the decay rate.
identify::FittedMode with_totals(const identify::FittedMode& mode, const identify::UncertaintyBudget& budget);

/// ID.json's `uncertainty` (keys "modes[K].f_hz", "modes[K].zeta", "youngs_modulus_pa") and
/// `uncertainty_method`; and one estimate's budget as {total, components}.
void add_identify_uncertainty(const IdentifyBudgets& b, int bandwidth_blocks, nlohmann::json* j);
nlohmann::json estimate_uncertainty_json(const identify::ModulusEstimate& e);

}  // namespace flexid::app
