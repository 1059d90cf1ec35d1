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
/// Defined in src/statics_impl.h for every structure model (structure.h) and scalar (scalar_types.h).
template <typename System, typename T>
VectorX<T> solve_static(const System& sys, const Parameters<T>& p, const typename System::Load& load,
                        const Eigen::VectorXd& q_start, const StaticOptions& options = {},
                        StaticSummary* summary = nullptr);

}  // namespace flexid::ancf
