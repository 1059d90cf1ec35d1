// The sections of experiment.yaml that beam and plate share, and the readers of the two structures.
// Internal to apps/.
#pragma once

#include <string>

#include "flexid/ancf/experiments.h"
#include "flexid/identify/fit_options.h"
#include "flexid/identify/youngs_modulus.h"
#include "yaml_section.h"

namespace flexid::app {

/// `simulation:` (duration_s, step_s, spectral_radius) over the model's defaults.
void read_simulation_section(const YamlSection& top, ancf::SimulationSettings* settings);
/// `damping:` (alpha_per_s, beta_s).
void read_damping_section(const YamlSection& top, ancf::RayleighDamping* damping);
/// `initial:`: straight (the plate also accepts flat), static_tip_force (tip_force_n, D numbers) or
/// tip_velocity (tip_velocity_m_s, D numbers).
template <int D>
ancf::InitialCondition<D> read_initial_section(const YamlSection& top);
/// `fit:` (fit_yaml.cc) over *options.
void read_fit_section(const YamlSection& top, identify::FitOptions* options);

/// The top-level keys of a beam / plate file, and their `beam:` / `plate:` and `tip_body:` readers.
extern const std::vector<std::string> kBeamTopKeys, kPlateTopKeys;
ancf::CantileverSpec read_beam_spec(const YamlSection& top, identify::SpecTolerances* tolerances);
ancf::PlateSpec read_plate_spec(const YamlSection& top, identify::SpecTolerances* tolerances);
/// `measurement:` (scale_tolerance, origin_tolerance_m, angle_tolerance_deg, frame_rate_tolerance).
void read_measurement_section(const YamlSection& top, identify::SpecTolerances* tolerances);
/// A tolerance key (1 sigma): absent kToleranceNotGiven (the default applies), else a non-negative number.
double read_tolerance(const YamlSection& section, const std::string& key, const std::string& where);

}  // namespace flexid::app
