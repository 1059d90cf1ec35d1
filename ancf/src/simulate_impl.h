// The definitions behind simulate.h and impact.h, written once for every structure model; the
// instantiations are in simulate_beam.cc and simulate_plate.cc. Internal to ancf.
#pragma once

#include <Eigen/LU>

#include "flexid/ancf/errors.h"
#include "generalized_alpha_impl.h"
#include "flexid/ancf/impact.h"
#include "flexid/ancf/simulate.h"
#include "statics_impl.h"
#include "matrix_ops.h"

namespace flexid::ancf {

template <class Model>
Eigen::VectorXd impact_velocity(const Model& model, const Eigen::VectorXd& q, const Parameters<double>& p,
                                const Eigen::Matrix<double, Model::kDim, 1>& tip_velocity_m_s, double step_s) {
  typename Model::Matrix A = model.make_matrix(), M = model.make_matrix();
  model.iteration_matrix(q, 1.0, 0.0, step_s * step_s, p, 1.0, &A);  // M + h^2 K_t
  model.iteration_matrix(q, 1.0, 0.0, 0.0, p, 1.0, &M);
  typename Model::Solver solver;
  if (!solver.factorize(A)) throw SimulationError("impact velocity: singular M + h^2 K", 0.0);
  const Eigen::MatrixXd G = model.tip_force_directions();
  Eigen::MatrixXd X = G;
  solver.solve_in_place(X);
  // Once more through M (M + h^2 K)^{-1}: the weights become 1 / (1 + (omega h)^2)^2.
  X = matrix_ops::times(M, X);
  solver.solve_in_place(X);
  const Eigen::MatrixXd tip_per_impulse = G.transpose() * X;  // kDim x kDim
  return X * tip_per_impulse.partialPivLu().solve(tip_velocity_m_s);
}

template <class Model, typename T>
State<T> initial_state(const Model& model, const InitialCondition<Model::kDim>& initial, const Parameters<T>& p,
                       const SimulationSettings& settings) {
  using Shape = InitialShape;
  State<T> s;
  s.v = VectorX<T>::Zero(model.num_dofs());
  const Eigen::VectorXd q0 = model.reference_configuration();
  const auto no_force = Eigen::Matrix<double, Model::kDim, 1>::Zero().eval();
  switch (initial.shape) {
    case Shape::kStraight:
      s.q = q0.cast<T>();
      break;
    case Shape::kStaticTipForce:
      s.q = solve_static<Model, T>(model, p, model.tip_load(initial.tip_force_n), q0, settings.statics);
      break;
    case Shape::kTipVelocity: {
      s.q = solve_static<Model, T>(model, p, model.tip_load(no_force), q0, settings.statics);
      const Parameters<double> pd{value_of(p.stiffness_factor), value_of(p.alpha_per_s), value_of(p.beta_s),
                                  value_of(p.tip_mass_factor)};
      s.v = impact_velocity(model, values_of(s.q), pd, initial.tip_velocity_m_s, settings.integrator.step_s)
                .template cast<T>();
      break;
    }
  }
  return s;
}

template <class Model, typename T>
MarkerPath<T, Model::kDim> simulate_marker(const Model& model, const Experiment<Model>& experiment,
                                           const Parameters<T>& p, IntegratorSummary* summary,
                                           std::vector<Eigen::VectorXd>* shapes) {
  const SimulationSettings& settings = experiment.simulation;
  GeneralizedAlpha<Model, T> integrator(model, p, settings.integrator);
  integrator.initialize(initial_state<Model, T>(model, experiment.initial, p, settings));
  MarkerPath<T, Model::kDim> path;
  const size_t expected = static_cast<size_t>(settings.duration_s / settings.integrator.step_s) + 2;
  path.t_s.reserve(expected);
  path.position_m.reserve(expected);
  path.velocity_m_s.reserve(expected);
  auto record = [&](const State<T>& s, const VectorX<T>&) {
    path.t_s.push_back(s.t);
    path.position_m.push_back(model.template marker_position<T>(s.q));
    path.velocity_m_s.push_back(model.template marker_velocity<T>(s.q, s.v));
    if (shapes) shapes->push_back(values_of(s.q));
  };
  record(integrator.state(), integrator.acceleration());
  integrator.run_until(settings.duration_s, record);
  if (summary) *summary = integrator.summary();
  return path;
}

template <class Model>
MarkerPath<double, Model::kDim> simulate_marker(const Experiment<Model>& experiment, IntegratorSummary* summary) {
  const Model model(experiment.structure);
  return simulate_marker<Model, double>(model, experiment, model.nominal_parameters(), summary);
}

}  // namespace flexid::ancf

/// The instantiations of the structure-generic code for one model and scalar T.
#define FLEXID_ANCF_INSTANTIATE_SIMULATION(Model, T)                                                             \
  template class GeneralizedAlpha<Model, T>;                                                                    \
  template VectorX<T> solve_static<Model, T>(const Model&, const Parameters<T>&, const Model::Load&,           \
                                             const Eigen::VectorXd&, const StaticOptions&, StaticSummary*);     \
  template State<T> initial_state<Model, T>(const Model&, const InitialCondition<Model::kDim>&,                \
                                            const Parameters<T>&, const SimulationSettings&);                  \
  template MarkerPath<T, Model::kDim> simulate_marker<Model, T>(const Model&, const Experiment<Model>&,         \
                                                                const Parameters<T>&, IntegratorSummary*,       \
                                                                std::vector<Eigen::VectorXd>*);
