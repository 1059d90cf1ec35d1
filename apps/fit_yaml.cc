// The optional `fit:` section of experiment.yaml (docs/formats.md):
//   fit:
//     beta: false              # also fit beta_s            (one key per optional unknown of the
//     time_shift: false        # also fit t0                 table in identify/fit_unknowns.h)
//     calibration: false       # a small rotation and offset of the calibration
//     tip_mass: false          # the tip mass
//     initial_time_shift_s: 0.0
//     max_time_shift_s: 0.5
//     loss: squared            # squared, huber or cauchy
//     loss_scale_m: 1.0e-3
//     max_iterations: 50
//     step_tolerance_of_std: 0.01  # converged: a step below this share of each std (0: Ceres's tolerances)
//     estimates: true          # period / decay / lag estimates before the least squares
//     uncertainty_budget: true # the budget of every estimate (docs/uncertainty.md)
//     refine_mesh: true        # its discretisation component (one simulation of a mesh twice as fine)
//     refine_step: true        # its time-step component (one simulation at half the step)
//     structure_inputs: true   # its structure inputs' components (two simulations each, then refits)
//     refit_tolerance: 0.05    # those refits stop at this share of each linearised total (0: no refits)
#include "fit_yaml.h"

#include <algorithm>
#include <climits>

#include "experiment_sections.h"
#include "flexid/identify/fit_unknowns.h"
#include "input_error.h"

namespace flexid::app {

bool parse_loss(const std::string& name, identify::FitOptions::Loss* loss) {
  if (name == "squared" || name == "none") {
    *loss = identify::FitOptions::Loss::kSquared;
  } else if (name == "huber") {
    *loss = identify::FitOptions::Loss::kHuber;
  } else if (name == "cauchy") {
    *loss = identify::FitOptions::Loss::kCauchy;
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> fit_unknown_options() {
  std::vector<std::string> out;
  for (const identify::FitUnknownInfo& u : identify::fit_unknown_table())
    if (*u.option && std::find(out.begin(), out.end(), u.option) == out.end()) out.push_back(u.option);
  return out;
}

FitFlag fit_option_flag(const std::string& option) {
  for (const identify::FitUnknownInfo& u : identify::fit_unknown_table())
    if (option == u.option) return u.enabled;
  return nullptr;
}

void read_fit_section(const YamlSection& top, identify::FitOptions* o) {
  std::vector<std::string> keys = fit_unknown_options();
  for (const char* k : {"initial_time_shift_s", "max_time_shift_s", "loss", "loss_scale_m", "max_iterations",
                        "step_tolerance_of_std", "estimates", "uncertainty_budget", "refine_mesh", "refine_step", "structure_inputs",
                        "refit_tolerance"})
    keys.push_back(k);
  const auto fit = top.optional_section("fit", keys);
  if (!fit) return;
  for (const std::string& option : fit_unknown_options()) {
    const FitFlag flag = fit_option_flag(option);
    o->*flag = fit->boolean_or(option, o->*flag);
  }
  o->initial_time_shift_s = fit->number_or("initial_time_shift_s", o->initial_time_shift_s);
  o->max_time_shift_s = fit->non_negative_or("max_time_shift_s", o->max_time_shift_s);
  if (fit->has("loss") && !parse_loss(fit->text("loss"), &o->loss))
    fit->fail("loss", "'fit.loss' must be squared, huber or cauchy");
  o->loss_scale_m = fit->positive_or("loss_scale_m", o->loss_scale_m);
  o->max_iterations = fit->integer_in_or("max_iterations", 1, INT_MAX, o->max_iterations);
  o->step_tolerance_of_std = fit->non_negative_or("step_tolerance_of_std", o->step_tolerance_of_std);
  const bool estimates = fit->boolean_or("estimates", true);
  o->estimate_youngs_modulus = o->estimate_alpha = o->estimate_time_shift = estimates;
  o->uncertainty.enabled = fit->boolean_or("uncertainty_budget", o->uncertainty.enabled);
  o->uncertainty.refine_mesh = fit->boolean_or("refine_mesh", o->uncertainty.refine_mesh);
  o->uncertainty.refine_step = fit->boolean_or("refine_step", o->uncertainty.refine_step);
  o->uncertainty.structure_inputs = fit->boolean_or("structure_inputs", o->uncertainty.structure_inputs);
  o->uncertainty.refit_tolerance = fit->non_negative_or("refit_tolerance", o->uncertainty.refit_tolerance);
  try {
    o->validate();
  } catch (const std::exception& e) {
    fit->fail("", e.what());
  }
}

}  // namespace flexid::app
