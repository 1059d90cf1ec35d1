// A simulated experiment: the structure (beam or plate), how it starts, how long it runs.
#pragma once

#include "flexid/ancf/initial_condition.h"
#include "flexid/ancf/simulation_settings.h"

namespace flexid::ancf {

/// One experiment on a structure model (CantileverModel, PlateModel: see structure.h). The solver
/// settings start at the model's defaults (a thin plate needs other ones than a beam).
template <class M>
struct Experiment {
  using Model = M;
  using Spec = typename Model::Spec;
  static constexpr int kDim = Model::kDim;

  Spec structure;                       ///< geometry, material, tip body, marker, gravity, damping
  InitialCondition<kDim> initial;
  SimulationSettings simulation = Model::default_simulation();
};

}  // namespace flexid::ancf
