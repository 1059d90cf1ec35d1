// The generalized-alpha integrator (Chung & Hulbert 1993, in the form of Arnold & Brüls 2007) for
// the stiff equations of motion of an ANCF model, with Newton iterations on a reused factorisation.
#pragma once

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "flexid/ancf/errors.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/scalar.h"
#include "flexid/ancf/state.h"

namespace flexid::ancf {

struct IntegratorOptions {
  double step_s = 1.0e-3;
  /// rho_inf in [0, 1]: the amplification of infinitely fast modes (1: no numerical damping,
  /// 0: they are annihilated in one step). Low modes are not damped at any rho_inf (second order).
  double spectral_radius = 0.9;
  /// Newton stops when every coordinate's correction is below tolerance * its scale (the beam length
  /// for positions, 1 for slopes): a unit-aware norm.
  double tolerance = 1.0e-10;
  int max_newton_iterations = 8;
  /// Keep the factorised iteration matrix across iterations and steps while Newton contracts fast.
  bool reuse_factorization = true;
  /// Refactorise when a Newton iteration contracts the correction by less than this.
  double slow_contraction = 0.3;
  /// Refactorise at the first iteration of every step (and reuse within it). For a thin plate, whose
  /// membrane stiffness turns with it, a factorisation from an earlier step does not contract.
  bool refactor_every_step = false;

  /// Throws std::invalid_argument naming the first bad option.
  void validate() const;
};

/// What the integrator did, for benchmarks and logs.
struct IntegratorSummary {
  long steps = 0;
  long newton_iterations = 0;
  long factorizations = 0;
  long residual_evaluations = 0;
  double max_correction = 0.0;  ///< largest converged correction in the unit-aware norm (<= 1)
  std::string brief_report() const;
};

/// Integrates M(q) a + f(q, v) = 0 with generalized-alpha. System is a model (CantileverModel,
/// PlateModel) providing num_dofs(), coordinate_scale(), residual<T>(q, v, a, p, &r),
/// iteration_matrix(q, c_m, c_d, c_k, p, 1.0, &S), make_matrix(), check_state(q) and the types
/// Matrix and Solver. The Newton matrix is formed from the value parts of T; the residual is in
/// T, so derivatives of the solution with respect to Parameters<T> converge with the values.
template <typename System, typename T>
class GeneralizedAlpha {
 public:
  using Observer = std::function<void(const State<T>& state, const VectorX<T>& acceleration)>;

  GeneralizedAlpha(const System& system, const Parameters<T>& parameters, const IntegratorOptions& options)
      : sys_(system), p_(parameters), opt_(options), S_(system.make_matrix()) {
    opt_.validate();
    const double r = opt_.spectral_radius;
    am_ = (2.0 * r - 1.0) / (r + 1.0);
    af_ = r / (r + 1.0);
    gamma_ = 0.5 + af_ - am_;
    beta_ = 0.25 * (gamma_ + 0.5) * (gamma_ + 0.5);
    const double h = opt_.step_s;
    da_ = (1.0 - af_) / (1.0 - am_);  // d acc_alg / d a
    cq_ = h * h * beta_ * da_;        // d q / d a
    cv_ = h * gamma_ * da_;           // d v / d a
    pd_.stiffness_factor = value_of(p_.stiffness_factor);
    pd_.alpha_per_s = value_of(p_.alpha_per_s);
    pd_.beta_s = value_of(p_.beta_s);
    pd_.tip_mass_factor = value_of(p_.tip_mass_factor);
  }

  /// Starts from a state: solves M(q0) a0 = -f(q0, v0) for the initial acceleration.
  void initialize(const State<T>& s0) {
    state_ = s0;
    const int n = sys_.num_dofs();
    VectorX<T> r;
    a_ = VectorX<T>::Zero(n);
    sys_.residual(state_.q, state_.v, a_, p_, &r);
    ++summary_.residual_evaluations;
    check_finite(r, "initial forces");
    refactor(values_of(state_.q), 1.0, 0.0, 0.0);
    a_ = -solve(r);
    if constexpr (!kIsPlainScalar<T>) {
      // The residual is linear in a with the matrix just factorised, but its T parts (a tip mass
      // factor in M(q)) are not in that matrix: refine so that the derivative parts of a0 converge.
      for (int it = 0; it < 3; ++it) {
        sys_.residual(state_.q, state_.v, a_, p_, &r);
        ++summary_.residual_evaluations;
        a_ -= solve(r);
      }
    }
    acc_ = a_;
    factor_valid_ = false;  // that was the mass matrix, not the iteration matrix
    valid_ = true;
  }

  const State<T>& state() const { return state_; }
  const VectorX<T>& acceleration() const { return a_; }
  const IntegratorSummary& summary() const { return summary_; }

  /// One step of size options.step_s; throws SimulationError when it cannot be taken.
  void step() {
    if (!valid_) throw std::logic_error("GeneralizedAlpha: step() before initialize()");
    const double h = opt_.step_s;
    const double t1 = state_.t + h;
    // Newmark parts that do not depend on a_{n+1}.
    const VectorX<T> q_base = state_.q + h * state_.v + (h * h * (0.5 - beta_)) * acc_;
    const VectorX<T> v_base = state_.v + (h * (1.0 - gamma_)) * acc_;
    const VectorX<T> acc_base = (af_ * a_ - am_ * acc_) / (1.0 - am_);
    if (opt_.refactor_every_step) factor_valid_ = false;
    for (int attempt = 0; attempt < 2; ++attempt) {
      const bool fresh_each_iteration = attempt == 1 || !opt_.reuse_factorization;
      VectorX<T> a1 = a_;  // predictor: the last acceleration
      VectorX<T> q1, v1, r;
      double last_err = 0.0;
      bool ok = false;
      for (int it = 0; it < opt_.max_newton_iterations; ++it) {
        const VectorX<T> acc1 = acc_base + da_ * a1;
        q1 = q_base + (h * h * beta_) * acc1;
        v1 = v_base + (h * gamma_) * acc1;
        sys_.residual(q1, v1, a1, p_, &r);
        ++summary_.residual_evaluations;
        if (!all_finite_vector(r)) break;
        if (fresh_each_iteration || !factor_valid_) refactor(values_of(q1), 1.0, cv_, cq_);
        const VectorX<T> da = solve(r);
        a1 -= da;
        ++summary_.newton_iterations;
        double err = 0.0;
        const Eigen::VectorXd& scale = sys_.coordinate_scale();
        for (Eigen::Index i = 0; i < da.size(); ++i)
          err = std::max(err, cq_ * max_abs_part(da[i]) / (opt_.tolerance * scale[i]));
        if (!std::isfinite(err)) break;
        if (err <= 1.0) {
          const VectorX<T> acc1n = acc_base + da_ * a1;
          q1 = q_base + (h * h * beta_) * acc1n;
          v1 = v_base + (h * gamma_) * acc1n;
          acc_ = acc1n;
          summary_.max_correction = std::max(summary_.max_correction, err);
          ok = true;
          break;
        }
        if (it > 0 && err > opt_.slow_contraction * last_err) {
          if (!fresh_each_iteration) break;  // stale matrix: retry the step with fresh ones
        }
        last_err = err;
      }
      if (ok) {
        if (const std::string bad = sys_.check_state(values_of(q1)); !bad.empty())
          throw SimulationError(failure_text(t1, bad), state_.t);
        state_.q = std::move(q1);
        state_.v = std::move(v1);
        state_.t = t1;
        a_ = std::move(a1);
        ++summary_.steps;
        return;
      }
      factor_valid_ = false;
      if (attempt == 1 || !opt_.reuse_factorization) {
        double rn = 0.0;
        for (Eigen::Index i = 0; i < r.size(); ++i) rn = std::max(rn, std::abs(value_of(r[i])));
        std::ostringstream why;
        why << "Newton did not converge in " << opt_.max_newton_iterations << " iterations (largest residual "
            << rn << ")";
        throw SimulationError(failure_text(t1, why.str()), state_.t);
      }
    }
  }

  /// Steps until t_end (within half a step), calling observer after every step.
  void run_until(double t_end, const Observer& observer) {
    while (state_.t < t_end - 0.5 * opt_.step_s) {
      step();
      if (observer) observer(state_, a_);
    }
  }

 private:
  static bool all_finite_vector(const VectorX<T>& x) {
    for (Eigen::Index i = 0; i < x.size(); ++i)
      if (!all_finite(x[i])) return false;
    return true;
  }
  void check_finite(const VectorX<T>& x, const char* what) const {
    if (!all_finite_vector(x)) throw SimulationError(failure_text(state_.t, std::string(what) + " are not finite"), state_.t);
  }
  std::string failure_text(double t, const std::string& why) const {
    std::ostringstream s;
    s << "simulation failed at t = " << t << " s (step " << summary_.steps + 1 << " of " << opt_.step_s << " s): " << why;
    return s.str();
  }
  void refactor(const Eigen::VectorXd& q, double cm, double cd, double ck) {
    sys_.iteration_matrix(q, cm, cd, ck, pd_, 1.0, &S_);
    factor_valid_ = solver_.factorize(S_);
    ++summary_.factorizations;
    if (!factor_valid_) throw SimulationError(failure_text(state_.t, "singular iteration matrix"), state_.t);
  }
  VectorX<T> solve(const VectorX<T>& r) const {
    if constexpr (kIsPlainScalar<T>) {
      Eigen::VectorXd x = r;
      solver_.solve_in_place(x);
      return x;
    } else {
      Eigen::MatrixXd b = parts_of(r);
      solver_.solve_in_place(b);
      return from_parts<T>(b);
    }
  }

  const System& sys_;
  Parameters<T> p_;
  Parameters<double> pd_;
  IntegratorOptions opt_;
  typename System::Matrix S_;
  typename System::Solver solver_;
  bool factor_valid_ = false;
  bool valid_ = false;
  double am_, af_, gamma_, beta_, da_, cq_, cv_;
  State<T> state_;
  VectorX<T> a_;    // a_n, the true acceleration
  VectorX<T> acc_;  // the algorithmic acceleration of Arnold & Brüls
  IntegratorSummary summary_;
};

}  // namespace flexid::ancf
