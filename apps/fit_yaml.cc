#include "fit_yaml.h"

#include "input_error.h"
#include "yaml_section.h"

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

void read_fit_options(const std::string& file, identify::FitOptions* o) {
  const YAML::Node root = load_yaml_file(file);
  if (!root.IsMap() || !root["fit"]) return;
  // The top level is checked by read_experiment; here only the `fit:` mapping.
  const YamlSection top(file, root, "", {"beam", "plate", "tip_body", "marker_offset_m", "gravity_m_s2", "damping",
                                         "initial", "simulation", "description", "fit",
                                         "marker_attachment_m"});
  const auto fit = top.optional_section(
      "fit", {"beta", "time_shift", "calibration", "tip_mass", "initial_time_shift_s", "max_time_shift_s", "loss",
              "loss_scale_m", "max_iterations", "estimates"});
  if (!fit) return;
  o->fit_beta = fit->boolean_or("beta", o->fit_beta);
  o->fit_time_shift = fit->boolean_or("time_shift", o->fit_time_shift);
  o->fit_calibration = fit->boolean_or("calibration", o->fit_calibration);
  o->fit_tip_mass = fit->boolean_or("tip_mass", o->fit_tip_mass);
  o->initial_time_shift_s = fit->number_or("initial_time_shift_s", o->initial_time_shift_s);
  o->max_time_shift_s = fit->number_or("max_time_shift_s", o->max_time_shift_s);
  if (fit->has("loss") && !parse_loss(fit->text("loss"), &o->loss))
    fit->fail("loss", "'fit.loss' must be squared, huber or cauchy");
  o->loss_scale_m = fit->number_or("loss_scale_m", o->loss_scale_m);
  o->max_iterations = fit->integer_or("max_iterations", o->max_iterations);
  const bool estimates = fit->boolean_or("estimates", true);
  o->estimate_youngs_modulus = o->estimate_alpha = o->estimate_time_shift = estimates;
  try {
    o->validate();
  } catch (const std::exception& e) {
    fit->fail("", e.what());
  }
}

}  // namespace flexid::app
