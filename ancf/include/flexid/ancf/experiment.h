// A simulated cantilever experiment: the structure, how it starts, how long it runs; and the run.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/cantilever.h"
#include "flexid/ancf/cantilever_model.h"
#include "flexid/ancf/generalized_alpha.h"
#include "flexid/ancf/state.h"
#include "flexid/ancf/statics.h"

namespace flexid::ancf {

/// How the experiment starts at t = 0 (interface.md's `initial:`).
struct InitialCondition {
  enum class Shape {
    kStraight,        ///< straight along the clamp direction, at rest
    kStaticTipForce,  ///< the equilibrium under gravity and tip_force_n on the free end, at rest, released
    kTipVelocity,     ///< the gravity equilibrium; the free end node (and the tip body on it) moving at
                      ///< tip_velocity_m_s, every other node at rest: an impact of vanishing duration
  };
  Shape shape = Shape::kStraight;
  Eigen::Vector2d tip_force_n = Eigen::Vector2d::Zero();
  Eigen::Vector2d tip_velocity_m_s = Eigen::Vector2d::Zero();
};

struct SimulationSettings {
  double duration_s = 10.0;
  IntegratorOptions integrator;  ///< integrator.step_s is also the output step
  StaticOptions statics;
};

struct CantileverExperiment {
  CantileverSpec beam;
  InitialCondition initial;
  SimulationSettings simulation;
};

/// The state at t = 0 (statics in T when the initial shape is an equilibrium, so that its
/// derivatives with respect to p are exact too).
template <typename T>
State<T> initial_state(const CantileverModel& model, const InitialCondition& initial, const Parameters<T>& p,
                       const StaticOptions& statics = {}) {
  State<T> s;
  const int n = model.num_dofs();
  s.v = VectorX<T>::Zero(n);
  switch (initial.shape) {
    case InitialCondition::Shape::kStraight:
      s.q = model.straight_configuration().cast<T>();
      break;
    case InitialCondition::Shape::kStaticTipForce:
      s.q = solve_static<CantileverModel, T>(model, p, initial.tip_force_n, model.straight_configuration(), statics);
      break;
    case InitialCondition::Shape::kTipVelocity:
      s.q = solve_static<CantileverModel, T>(model, p, Eigen::Vector2d::Zero(), model.straight_configuration(),
                                             statics);
      s.v.template tail<4>().template head<2>() = initial.tip_velocity_m_s.cast<T>();
      break;
  }
  return s;
}

/// The marker's path sampled every output step, from t = 0.
template <typename T>
struct MarkerPath {
  std::vector<double> t_s;
  std::vector<Vector2<T>> position_m;
  std::vector<Vector2<T>> velocity_m_s;
};

/// Simulates the experiment with parameters p and records the marker point after every step
/// (and at t = 0). `shapes`, when not null, receives the coordinates q at every step (double).
template <typename T>
MarkerPath<T> simulate_marker(const CantileverModel& model, const CantileverExperiment& experiment,
                              const Parameters<T>& p, IntegratorSummary* summary = nullptr,
                              std::vector<Eigen::VectorXd>* shapes = nullptr) {
  GeneralizedAlpha<CantileverModel, T> integrator(model, p, experiment.simulation.integrator);
  integrator.initialize(initial_state<T>(model, experiment.initial, p, experiment.simulation.statics));
  MarkerPath<T> path;
  const size_t expected = static_cast<size_t>(experiment.simulation.duration_s / experiment.simulation.integrator.step_s) + 2;
  path.t_s.reserve(expected);
  path.position_m.reserve(expected);
  path.velocity_m_s.reserve(expected);
  auto record = [&](const State<T>& s, const VectorX<T>&) {
    path.t_s.push_back(s.t);
    path.position_m.push_back(model.marker_position<T>(s.q));
    path.velocity_m_s.push_back(model.marker_velocity<T>(s.q, s.v));
    if (shapes) shapes->push_back(values_of(s.q));
  };
  record(integrator.state(), integrator.acceleration());
  integrator.run_until(experiment.simulation.duration_s, record);
  if (summary) *summary = integrator.summary();
  return path;
}

/// The default-parameter, double-precision run of an experiment.
MarkerPath<double> simulate_marker(const CantileverExperiment& experiment, IntegratorSummary* summary = nullptr);

}  // namespace flexid::ancf
