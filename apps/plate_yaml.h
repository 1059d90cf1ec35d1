// A plate experiment.yaml (the `plate:` section) to the library's plate experiment, and its simulation.
#pragma once

#include <string>

#include "flexid/ancf/plate_experiment.h"

namespace flexid::app {

/// True when the file's top level has a `plate:` section (it is read by read_plate_experiment).
bool is_plate_experiment(const std::string& file);

/// Reads a plate experiment (keys in the README's `## ANCF plate` section). Throws InputError naming
/// the file, line and key.
ancf::PlateExperiment read_plate_experiment(const std::string& file);

/// `flexid simulate` of a plate experiment: SIM.csv with t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s to
/// `output` (stdout when empty).
void simulate_plate_experiment(const std::string& file, const std::string& output);

}  // namespace flexid::app
