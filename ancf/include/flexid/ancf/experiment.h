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
    kTipVelocity,     ///< the gravity equilibrium set moving by a short impulse on the free end node:
                      ///< see impact_velocity(); the end node moves at tip_velocity_m_s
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

/// The velocity field v0 [m/s, 1/s] of an impact on the free end node at the state q (at rest), lasting
/// about one time step h: v0 = (M + h^2 K_t)^{-1} M (M + h^2 K_t)^{-1} E lambda, with E the end
/// node's position rows and the impulse lambda [N s] chosen so that the end node moves at
/// tip_velocity. Mode k of the beam gets the impulse response of an instantaneous impact times
/// 1 / (1 + (omega_k h)^2)^2: the modes the step
/// resolves are struck as by a hammer, the unresolved ones (the element-level and axial modes,
/// omega ~ 1e4-1e5 rad/s) barely, which is what an impact of finite duration does. (Giving the
/// velocity to the end node alone instead, the others at rest, excites those modes so hard that
/// Newton fails within a few 1 ms steps even at 0.05 m/s.) Computed in double from the value parts.
Eigen::VectorXd impact_velocity(const CantileverModel& model, const Eigen::VectorXd& q, const Parameters<double>& p,
                                const Eigen::Vector2d& tip_velocity_m_s, double step_s);

/// The state at t = 0 (statics in T when the initial shape is an equilibrium, so that its
/// derivatives with respect to p are exact too; the impact velocity field of kTipVelocity is a
/// double, its derivatives with respect to p are left out). step_s is the time step of the run
/// (the duration of the impact of kTipVelocity).
template <typename T>
State<T> initial_state(const CantileverModel& model, const InitialCondition& initial, const Parameters<T>& p,
                       const StaticOptions& statics = {}, double step_s = 1.0e-3) {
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
      {
        const Parameters<double> pd{value_of(p.stiffness_factor), value_of(p.alpha_per_s), value_of(p.beta_s),
                                    value_of(p.tip_mass_factor)};
        s.v = impact_velocity(model, values_of(s.q), pd, initial.tip_velocity_m_s, step_s).template cast<T>();
      }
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
  integrator.initialize(initial_state<T>(model, experiment.initial, p, experiment.simulation.statics,
                                         experiment.simulation.integrator.step_s));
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
