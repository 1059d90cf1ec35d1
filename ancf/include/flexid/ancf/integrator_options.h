// The generalized-alpha integrator's options and what it reports.
#pragma once

#include <limits>
#include <string>

namespace flexid::ancf {

struct IntegratorOptions {
  double step_s = 1.0e-3;
  /// rho_inf in [0, 1]: the amplification of infinitely fast modes (1: no numerical damping,
  /// 0: they are annihilated in one step). Low modes are not damped at any rho_inf (second order).
  double spectral_radius = 0.9;
  /// Newton stops when the error left in every coordinate is estimated below tolerance * its scale
  /// (the beam length for positions, 1 for slopes): a unit-aware norm. The estimate is the last
  /// correction, or, from the second iteration on, the last correction times theta / (1 - theta)
  /// with theta the observed contraction (Hairer & Wanner's stopping rule for simplified Newton).
  double tolerance = 1.0e-8;
  int max_newton_iterations = 8;
  /// Keep the factorised iteration matrix across iterations and, while it still contracts fast,
  /// across steps; false: a fresh matrix at every iteration (full Newton).
  bool reuse_factorization = true;
  /// Refactorise (at the current iterate) when a Newton iteration contracts the correction by less
  /// than this.
  double slow_contraction = 0.3;
  /// Never carry a factorisation over from an earlier step. For a thin plate, whose membrane
  /// stiffness turns with it, a factorisation from an earlier step does not contract.
  bool refactor_every_step = false;
  /// For systems that can keep the slowly varying part of their tangent from an earlier
  /// configuration (PlateModel: the elements' bending tangents; its membrane part is always fresh):
  /// reuse it for up to this many iteration matrices. A matrix formed within a step because Newton
  /// contracted slowly, and every matrix of a retried step, is exact. Only the Newton matrix
  /// changes, not the converged solution. 0 or 1: always exact.
  int tangent_reuse_steps = 0;
  /// A step that Newton cannot take (or that ends in a state check_state rejects) is split into
  /// substeps step_s / 2^k; a substep that fails too is halved again, down to this size [s]. Below
  /// it the run throws SimulationError naming the time and the substep.
  double min_step_s = 1.0e-6;
  /// Error control: a converged step of size h is accepted only when its local error estimate
  /// |(beta - 1/6) h^2 (a_{n+1} - a_n)| (Zienkiewicz & Xie's estimate for Newmark, the one Hulbert &
  /// Jang use for generalized-alpha; value parts of T) is at most this times every coordinate's
  /// scale (the unit-aware norm of `tolerance`); otherwise the step is split and the substep halved.
  /// After a substep below 1/8 of it the next is doubled (the estimate grows as h^3); the next step
  /// starts at the substep reached, the full step again once a half step's estimate allows it.
  /// Infinity (the default here): no error control, a step is split only where Newton fails.
  /// The beam's default is 2e-4 (CantileverModel::default_simulation); the plate's is infinity. A
  /// fit's model uses infinity: its substeps must not depend on the parameters being fitted.
  double local_error_tolerance = std::numeric_limits<double>::infinity();
  /// A ceres::Jet run computes its values on a second thread, a double run ahead of it, while this
  /// one solves for the derivative parts step by step (the values do not depend on them), with the
  /// element tangents at the step's values where the system has a Linearisation (the beam), else
  /// with the double run's Newton factorisations, handed over with the steps (the plate): the same
  /// values, the derivative parts within Newton's tolerance of a serial run's, in 0.6-0.7 of the
  /// wall time where a core is free. Off by default; the fit turns it on where it runs one
  /// simulation at a time.
  bool derivative_thread = false;

  /// Throws std::invalid_argument naming the first bad option.
  void validate() const;
};

/// What the integrator did, for benchmarks and logs.
struct IntegratorSummary {
  long steps = 0;
  long newton_iterations = 0;
  long factorizations = 0;
  long residual_evaluations = 0;
  long jet_residual_evaluations = 0;  ///< of those, in the derivative scalar (the derivative parts' solves)
  long substepped_steps = 0;  ///< steps split into substeps because Newton failed on the full one
  long substeps = 0;           ///< the accepted substeps of those steps
  long rejected_substeps = 0;  ///< converged steps and substeps the local error estimate rejected (then halved)
  double smallest_step_s = 0.0;  ///< the smallest step or substep taken (0 before the first step)
  double max_local_error = 0.0;  ///< largest local error estimate of an accepted substep (unit-aware, <= local_error_tolerance)
  double max_correction = 0.0;  ///< largest converged correction in the unit-aware norm (<= 1)
  std::string brief_report() const;
};

}  // namespace flexid::ancf
