// experiment.yaml (interface.md) to the library's experiment description.
#pragma once

#include <string>

#include "flexid/ancf/experiment.h"

namespace flexid::app {

/// Reads a beam experiment. Every key of interface.md, plus these extensions:
///   beam.clamp_angle_deg (default 0), simulation.spectral_radius (default 0.9).
/// Defaults: elements 8, no tip body, marker at the tip, gravity 9.81, no damping, straight
/// initial shape, 10 s at 1 ms. Throws InputError naming the file, line and key.
ancf::CantileverExperiment read_experiment(const std::string& file);

class YamlSection;
/// The `simulation:` section (duration_s, step_s, spectral_radius), shared by beam and plate files.
void read_simulation_section(const YamlSection& top, ancf::SimulationSettings* settings);
/// The `damping:` section (alpha_per_s, beta_s).
void read_damping_section(const YamlSection& top, ancf::RayleighDamping* damping);

}  // namespace flexid::app
