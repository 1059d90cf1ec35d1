// A simulated plate experiment: the plate, how it starts, how long it runs; and the run.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/experiment.h"
#include "flexid/ancf/generalized_alpha.h"
#include "flexid/ancf/plate_model.h"
#include "flexid/ancf/state.h"
#include "flexid/ancf/statics.h"

namespace flexid::ancf {

/// How the plate starts at t = 0 (the `initial:` of a plate experiment.yaml).
struct PlateInitialCondition {
  enum class Shape {
    kFlat,            ///< flat in the x-z plane, at rest, released (gravity then bends it)
    kStaticTipForce,  ///< the equilibrium under gravity and tip_force_n, at rest, released
    kTipVelocity,     ///< the gravity equilibrium; the free edge's nodes (and the tip body) moving at
                      ///< tip_velocity_m_s, every other node at rest
  };
  Shape shape = Shape::kFlat;
  /// Applied at the tip body's attachment point (the marker's when there is no tip body) [N].
  Eigen::Vector3d tip_force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_velocity_m_s = Eigen::Vector3d::Zero();
};

struct PlateExperiment {
  PlateSpec plate;
  PlateInitialCondition initial;
  SimulationSettings simulation;
  /// A thin plate's membrane stiffness turns with it: refactorise the iteration matrix every step.
  /// Statics stop at 1e-8 of the unit-aware norm (4 nm on a 0.4 m plate): the round-off of the
  /// membrane forces (E h 1e-16 b ~ 1e-9 N) moves the soft bending directions by ~1e-10 m, so the
  /// default 1e-11 can be out of reach.
  /// Its bending tangent turns slowly (stiffness ~ h^3 against the membrane's ~ h): the elements'
  /// bending tangents are reused for 20 iteration matrices (the paper's plate still takes 2.0 Newton
  /// iterations per step; 2.4 s -> 2.9 s CPU for its 10 s when they are always fresh).
  PlateExperiment() {
    simulation.integrator.refactor_every_step = true;
    simulation.integrator.tangent_reuse_steps = 20;
    simulation.statics.tolerance = 1e-8;
  }
};

/// Where the tip force of the initial condition acts: across the free edge from its centre [m].
inline double tip_force_point_m(const PlateSpec& s) {
  return s.tip_body ? s.tip_body->attachment_m : s.marker_attachment_m;
}

template <typename T>
State<T> initial_state(const PlateModel& model, const PlateInitialCondition& initial, const Parameters<T>& p,
                       const StaticOptions& statics = {}) {
  State<T> s;
  const int n = model.num_dofs();
  s.v = VectorX<T>::Zero(n);
  PlateLoad load;
  switch (initial.shape) {
    case PlateInitialCondition::Shape::kFlat:
      s.q = model.flat_configuration().cast<T>();
      break;
    case PlateInitialCondition::Shape::kStaticTipForce:
      load.force = model.point_force(tip_force_point_m(model.spec()), initial.tip_force_n);
      s.q = solve_static<PlateModel, T>(model, p, load, model.flat_configuration(), statics);
      break;
    case PlateInitialCondition::Shape::kTipVelocity:
      s.q = solve_static<PlateModel, T>(model, p, load, model.flat_configuration(), statics);
      for (int j = 0; j <= model.spec().elements_y; ++j)
        s.v.template segment<3>(model.node_dof(model.spec().elements_x, j)) = initial.tip_velocity_m_s.cast<T>();
      break;
  }
  return s;
}

/// The marker's path sampled every step, from t = 0.
template <typename T>
struct PlateMarkerPath {
  std::vector<double> t_s;
  std::vector<Vec3<T>> position_m;
  std::vector<Vec3<T>> velocity_m_s;
};

/// Simulates the experiment with parameters p, recording the marker after every step (and at t = 0);
/// `shapes`, when not null, receives q at every step.
template <typename T>
PlateMarkerPath<T> simulate_plate_marker(const PlateModel& model, const PlateExperiment& experiment,
                                         const Parameters<T>& p, IntegratorSummary* summary = nullptr,
                                         std::vector<Eigen::VectorXd>* shapes = nullptr) {
  GeneralizedAlpha<PlateModel, T> integrator(model, p, experiment.simulation.integrator);
  integrator.initialize(initial_state<T>(model, experiment.initial, p, experiment.simulation.statics));
  PlateMarkerPath<T> path;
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

/// The nominal-parameter, double-precision run of a plate experiment.
PlateMarkerPath<double> simulate_plate_marker(const PlateExperiment& experiment, IntegratorSummary* summary = nullptr);

}  // namespace flexid::ancf
