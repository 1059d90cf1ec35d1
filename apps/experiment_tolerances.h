// The optional tolerance keys of experiment.yaml (flexid extensions, standard uncertainties, 1 sigma):
// beam.length_tolerance_m, beam.density_tolerance_kg_m3, beam.cross_section.diameter_tolerance_m
// (or width_tolerance_m, thickness_tolerance_m), tip_body.mass_tolerance_kg.
#pragma once

#include <string>

#include "flexid/identify/youngs_modulus.h"

namespace flexid::app {

/// Reads the tolerance keys of an experiment file that read_experiment() has accepted; absent keys
/// are 0. Throws InputError naming the file, line and key for a negative or non-numeric value.
identify::SpecTolerances read_experiment_tolerances(const std::string& file);

}  // namespace flexid::app
