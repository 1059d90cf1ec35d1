// The definition of statics.h's solve_static; instantiated with the simulation (simulate_impl.h).
// Internal to ancf.
#pragma once

#include <algorithm>
#include <sstream>
#include <string>

#include "flexid/ancf/errors.h"
#include "flexid/ancf/statics.h"

namespace flexid::ancf {

template <typename System, typename T>
VectorX<T> solve_static(const System& sys, const Parameters<T>& p, const typename System::Load& load,
                        const Eigen::VectorXd& q_start, const StaticOptions& options, StaticSummary* summary) {
  options.validate();
  StaticSummary local;
  StaticSummary& sum = summary ? *summary : local;
  Parameters<double> pd{value_of(p.stiffness_factor), value_of(p.alpha_per_s), value_of(p.beta_s),
                        value_of(p.tip_mass_factor)};
  const Parameters<double> pstatic = pd;
  const int n = sys.num_dofs();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd& scale = sys.coordinate_scale();
  typename System::Matrix K = sys.make_matrix();
  typename System::Solver solver;

  // Newton at a fixed load factor; true when converged.
  auto newton = [&](Eigen::VectorXd& q, double lambda, double* residual_norm) {
    Eigen::VectorXd r;
    for (int it = 0; it < options.max_newton_iterations; ++it) {
      sys.residual(q, zero, zero, pstatic, lambda, load, &r);
      *residual_norm = r.cwiseAbs().maxCoeff();
      if (!r.allFinite()) return false;
      sys.iteration_matrix(q, 0.0, 0.0, 1.0, pstatic, lambda, &K);
      if (!solver.factorize(K)) return false;
      solver.solve_in_place(r);
      q -= r;
      ++sum.newton_iterations;
      const double err = (r.array().abs() / scale.array()).maxCoeff() / options.tolerance;
      if (!std::isfinite(err) || !sys.check_state(q).empty()) return false;
      if (err <= 1.0) return true;
    }
    return false;
  };

  Eigen::VectorXd q = q_start;
  double lambda = 0.0, dlambda = 1.0 / options.initial_load_steps, rn = 0.0;
  while (lambda < 1.0) {
    const double target = std::min(1.0, lambda + dlambda);
    Eigen::VectorXd trial = q;
    if (newton(trial, target, &rn)) {
      q = trial;
      lambda = target;
      ++sum.load_steps;
      dlambda = std::min(1.0, dlambda * 1.5);
    } else {
      ++sum.rejected_load_steps;
      dlambda *= 0.5;
      if (dlambda < options.min_load_increment) {
        std::ostringstream s;
        s << "static equilibrium not found: Newton failed beyond load factor " << lambda << " of 1 (residual " << rn
          << ")";
        throw SimulationError(s.str(), lambda);
      }
    }
  }
  if constexpr (kIsPlainScalar<T>) {
    return q;
  } else {
    // Refine in T at the converged point: the value parts stay, the derivative parts converge.
    VectorX<T> qt = q.template cast<T>();
    VectorX<T> r;
    const VectorX<T> zt = VectorX<T>::Zero(n);
    sys.iteration_matrix(q, 0.0, 0.0, 1.0, pstatic, 1.0, &K);
    if (!solver.factorize(K)) throw SimulationError("static equilibrium: singular tangent stiffness", 1.0);
    for (int it = 0; it < 3; ++it) {
      sys.residual(qt, zt, zt, p, 1.0, load, &r);
      Eigen::MatrixXd b = parts_of(r);
      solver.solve_in_place(b);
      qt -= from_parts<T>(b);
    }
    return qt;
  }
}

}  // namespace flexid::ancf
