#include "flexid/identify/fit_unknowns.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace flexid::identify {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
double none_below(const FitOptions&) { return -kInf; }
double none_above(const FitOptions&) { return kInf; }
double zero(const FitOptions&) { return 0.0; }
double positive_factor(const FitOptions&) { return 1.0e-3; }
double shift_below(const FitOptions& o) { return -o.max_time_shift_s; }
double shift_above(const FitOptions& o) { return o.max_time_shift_s; }
double small_rotation_below(const FitOptions&) { return -0.5; }
double small_rotation_above(const FitOptions&) { return 0.5; }
}  // namespace

const std::vector<FitUnknownInfo>& fit_unknown_table() {
  static const std::vector<FitUnknownInfo> table = {
      {FitUnknown::kYoungsModulus, "youngs_modulus_pa", "youngs_modulus_std_pa", "Pa", "", nullptr, true,
       FitScale::kStartValue, positive_factor, none_above, "Young's modulus (the plate: E11, E22 and E12 scaled alike)"},
      {FitUnknown::kAlpha, "alpha_per_s", "alpha_std_per_s", "1/s", "", nullptr, true, FitScale::kSi, zero, none_above,
       "Rayleigh's mass-proportional damping alpha"},
      {FitUnknown::kBeta, "beta_s", "beta_std_s", "s", "beta", &FitOptions::fit_beta, true, FitScale::kMilli, zero,
       none_above, "Rayleigh's stiffness-proportional damping beta"},
      {FitUnknown::kTimeShift, "time_shift_s", "time_shift_std_s", "s", "time_shift", &FitOptions::fit_time_shift,
       false, FitScale::kSi, shift_below, shift_above,
       "t0: the simulated time of frame time 0 (the camera started t0 after the release)"},
      {FitUnknown::kRotation, "rotation_rad", "rotation_std_rad", "rad", "calibration", &FitOptions::fit_calibration,
       false, FitScale::kSi, small_rotation_below, small_rotation_above,
       "a rotation about world z of the simulated marker (a small calibration error)"},
      {FitUnknown::kOffsetX, "offset_x_m", "offset_x_std_m", "m", "calibration", &FitOptions::fit_calibration, false,
       FitScale::kSi, none_below, none_above, "an offset along world x of the simulated marker"},
      {FitUnknown::kOffsetY, "offset_y_m", "offset_y_std_m", "m", "calibration", &FitOptions::fit_calibration, false,
       FitScale::kSi, none_below, none_above, "an offset along world y of the simulated marker"},
      {FitUnknown::kTipMass, "tip_mass_kg", "tip_mass_std_kg", "kg", "tip_mass", &FitOptions::fit_tip_mass, true,
       FitScale::kStartValue, positive_factor, none_above, "the tip body's mass (and its rotary inertia alike)"},
  };
  return table;
}

const FitUnknownInfo& fit_unknown_info(FitUnknown id) {
  for (const FitUnknownInfo& u : fit_unknown_table())
    if (u.id == id) return u;
  throw std::logic_error("fit: an unknown without a row in the table");
}

std::vector<FitUnknown> fitted_unknowns(const FitOptions& o) {
  std::vector<FitUnknown> out;
  for (const FitUnknownInfo& u : fit_unknown_table())
    if (!u.enabled || o.*(u.enabled)) out.push_back(u.id);
  return out;
}

std::vector<std::string> fit_unknown_names(const FitOptions& o) {
  std::vector<std::string> out;
  for (FitUnknown id : fitted_unknowns(o)) out.push_back(fit_unknown_info(id).name);
  return out;
}

void FitOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("FitOptions: " + what); };
  if (!std::isfinite(initial_time_shift_s)) bad("initial_time_shift_s must be finite");
  if (!(max_time_shift_s >= 0.0 && std::isfinite(max_time_shift_s))) bad("max_time_shift_s must be >= 0");
  if (fit_time_shift && std::abs(initial_time_shift_s) > max_time_shift_s)
    bad("|initial_time_shift_s| must be at most max_time_shift_s");
  if (!(loss_scale_m > 0.0)) bad("loss_scale_m must be positive");
  if (!(continuation_window_s >= 0.0)) bad("continuation_window_s must be >= 0");
  if (max_iterations < 1) bad("max_iterations must be at least 1");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) || !(parameter_tolerance >= 0.0))
    bad("tolerances must be >= 0");
  if (!(step_tolerance_of_std >= 0.0 && step_tolerance_of_std < 1.0)) bad("step_tolerance_of_std must be in [0, 1)");
  if (!(min_reciprocal_condition > 0.0 && min_reciprocal_condition < 1.0))
    bad("min_reciprocal_condition must be in (0, 1)");
  if (!(max_relative_std > 0.0) || !(alpha_std_floor_per_s > 0.0))
    bad("max_relative_std and alpha_std_floor_per_s must be positive");
  if (!(max_unexplained_share > 0.0 && max_unexplained_share <= 1.0)) bad("max_unexplained_share must be in (0, 1]");
  if (!(max_damping_ratio > 0.0)) bad("max_damping_ratio must be positive");
  if (!(uncertainty.refit_tolerance >= 0.0 && uncertainty.refit_tolerance < 1.0))
    bad("uncertainty.refit_tolerance must be in [0, 1)");
  if (uncertainty.refit_max_iterations < 1) bad("uncertainty.refit_max_iterations must be at least 1");
  try {
    uncertainty.tolerances.validate();
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }
}

}  // namespace flexid::identify
