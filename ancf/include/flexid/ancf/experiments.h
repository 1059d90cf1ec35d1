// The experiments flexid simulates: on the beam or on the plate, and one value holding either.
#pragma once

#include <variant>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/ancf/experiment.h"
#include "flexid/ancf/plate_model.h"

namespace flexid::ancf {

using BeamExperiment = Experiment<CantileverModel>;
using PlateExperiment = Experiment<PlateModel>;
/// An experiment.yaml read once: a beam or a plate experiment. Code that does not care which is
/// written once over Experiment<Model> and reached with std::visit.
using AnyExperiment = std::variant<BeamExperiment, PlateExperiment>;

/// "beam" or "plate".
const char* structure_name(const AnyExperiment& experiment);

}  // namespace flexid::ancf
