// experiment.yaml (docs/formats.md) read once into one value that every verb uses.
#pragma once

#include <string>

#include "flexid/ancf/experiments.h"
#include "flexid/identify/fit_options.h"
#include "flexid/identify/youngs_modulus.h"

namespace flexid::app {

/// Everything an experiment.yaml says: the beam or plate experiment, the `fit:` section (over the
/// fit's defaults) and the tolerance keys (1 sigma; kToleranceNotGiven when absent: the default).
struct ExperimentFile {
  std::string path;
  std::string description;
  ancf::AnyExperiment experiment;
  identify::FitOptions fit;
  identify::SpecTolerances tolerances;

  bool is_plate() const { return std::holds_alternative<ancf::PlateExperiment>(experiment); }
  const char* structure() const { return ancf::structure_name(experiment); }
};

/// Reads and checks an experiment.yaml: a `beam:` or a `plate:` section and the keys beside it
/// (docs/formats.md lists them with their units and defaults). Defaults when a key is absent: beam
/// elements 8 (plate mesh [4, 2]), no tip body, the marker at the tip, gravity 9.81, no damping,
/// `initial: {shape: straight}`, 10 s at 1 ms. Throws InputError naming the file, the line and the
/// key (an unknown key gets the nearest known one suggested).
ExperimentFile read_experiment_file(const std::string& path);

}  // namespace flexid::app
