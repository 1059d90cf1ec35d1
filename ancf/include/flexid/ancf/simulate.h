// The run of an experiment: its state at t = 0 and the marker path it simulates, for any structure
// model (structure.h) and scalar (scalar_types.h).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/experiment.h"
#include "flexid/ancf/integrator_options.h"
#include "flexid/ancf/marker_path.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/state.h"

namespace flexid::ancf {

/// The state at t = 0 of `initial` (initial_condition.h). An equilibrium is solved in T, so that its
/// derivatives with respect to p are exact too (statics.h); the impulse of kTipVelocity is computed
/// in double from the value parts (impact.h), its derivatives with respect to p are left out.
template <class Model, typename T>
State<T> initial_state(const Model& model, const InitialCondition<Model::kDim>& initial, const Parameters<T>& p,
                       const SimulationSettings& settings);

/// Simulates the experiment with parameters p (generalized-alpha, generalized_alpha.h) and records the
/// marker point at t = 0 and after every step. `shapes`, when not null, receives the coordinates q
/// (double) at the same instants. Throws SimulationError when a step or the initial shape fails.
template <class Model, typename T>
MarkerPath<T, Model::kDim> simulate_marker(const Model& model, const Experiment<Model>& experiment,
                                           const Parameters<T>& p, IntegratorSummary* summary = nullptr,
                                           std::vector<Eigen::VectorXd>* shapes = nullptr);

/// The nominal-parameter, double-precision run of an experiment.
template <class Model>
MarkerPath<double, Model::kDim> simulate_marker(const Experiment<Model>& experiment,
                                                IntegratorSummary* summary = nullptr);

}  // namespace flexid::ancf
