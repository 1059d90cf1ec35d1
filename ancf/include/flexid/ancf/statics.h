// Static equilibrium by Newton's method with adaptive load stepping.
#pragma once

#include <algorithm>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "flexid/ancf/errors.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/scalar.h"

namespace flexid::ancf {

struct StaticOptions {
  int initial_load_steps = 4;     ///< the load factor starts in increments of 1 / this
  int max_newton_iterations = 30; ///< per load step
  double tolerance = 1.0e-11;     ///< on the correction, in the unit-aware norm of the model
  double min_load_increment = 1.0e-5;
  void validate() const;
};

struct StaticSummary {
  int load_steps = 0;
  int rejected_load_steps = 0;
  int newton_iterations = 0;
  std::string brief_report() const;
};

/// Solves s Q^e(q) = lambda (Q^g(q) + F) for lambda = 1, from q_start (lambda = 0 must be in
/// equilibrium there, e.g. the straight configuration), stepping lambda up and halving the step
/// when Newton fails. For a Jet T the double solution is refined by Newton in T, which gives the
/// derivatives dq/dp of the equilibrium by the implicit function theorem.
/// Throws SimulationError (time_reached = the load factor reached) when it cannot get to 1.
template <typename System, typename T>
VectorX<T> solve_static(const System& sys, const Parameters<T>& p, const typename System::Load& load,
                        const Eigen::VectorXd& q_start, const StaticOptions& options = {},
                        StaticSummary* summary = nullptr) {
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
