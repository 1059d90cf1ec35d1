// The generalized-alpha integrator (Chung & Hulbert 1993, in the form of Arnold & Brüls 2007) for
// the stiff equations of motion of an ANCF model, with Newton iterations on a reused factorisation.
// Its definitions are in src/generalized_alpha_impl.h, compiled for every structure model
// (structure.h) and scalar (scalar_types.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "flexid/ancf/errors.h"
#include "flexid/ancf/integrator_options.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/scalar.h"
#include "flexid/ancf/state.h"

namespace flexid::ancf {

namespace detail {
// System::TangentCache when the system has one (see IntegratorOptions::tangent_reuse_steps).
template <typename System, typename = void>
struct TangentCacheOf {
  struct type {
    int max_age = 0;
    void invalidate() {}
  };
  static constexpr bool kPresent = false;
};
template <typename System>
struct TangentCacheOf<System, std::void_t<typename System::TangentCache>> {
  using type = typename System::TangentCache;
  static constexpr bool kPresent = true;
};
// Whether System has residual_with_tangents(q, v, a, p, &cache, &r) (double only): the residual
// and the element tangents of the iteration matrix at the same q in one pass.
template <typename System, typename = void>
struct HasResidualWithTangents : std::false_type {};
template <typename System>
struct HasResidualWithTangents<System, std::void_t<decltype(&System::residual_with_tangents)>> : std::true_type {};
// System::Linearisation when the system has one: linearise(q, &lin) and residual(q, v, a, p, lin, &r)
// for derivative-scalar residuals at q's values (the derivative parts' iterations).
template <typename System, typename = void>
struct LinearisationOf {
  struct type {};
  static constexpr bool kPresent = false;
};
template <typename System>
struct LinearisationOf<System, std::void_t<typename System::Linearisation>> {
  using type = typename System::Linearisation;
  static constexpr bool kPresent = true;
};
// What a double run hands a derivative-scalar run that follows it (run_following).
struct FollowedStep {
  enum Kind { kAccepted, kStepDone, kFailed } kind = kAccepted;
  double h = 0.0, t = 0.0;
  Eigen::VectorXd acc_used, q, v, a, acc;
  std::string what;              // kFailed: the message
  bool simulation_error = false;  // kFailed: a SimulationError (else another exception)
  // A system without a Linearisation: the factorised Newton matrix the step ended with (a
  // System::Solver, shared by the steps that used the same one), which a serial run's derivative
  // parts would be iterated with.
  std::shared_ptr<const void> newton_factor;
};
}  // namespace detail

/// Integrates M(q) a + f(q, v) = 0 with generalized-alpha. System is a model (CantileverModel,
/// PlateModel) providing num_dofs(), coordinate_scale(), residual<T>(q, v, a, p, &r),
/// iteration_matrix(q, c_m, c_d, c_k, p, 1.0, &S), make_matrix(), check_state(q) and the types
/// Matrix and Solver. The Newton matrix is formed from the value parts of T; the residual is in
/// T, so derivatives of the solution with respect to Parameters<T> converge with the values.
template <typename System, typename T>
class GeneralizedAlpha {
 public:
  using Observer = std::function<void(const State<T>& state, const VectorX<T>& acceleration)>;

  GeneralizedAlpha(const System& system, const Parameters<T>& parameters, const IntegratorOptions& options);

  /// Starts from a state: solves M(q0) a0 = -f(q0, v0) for the initial acceleration.
  void initialize(const State<T>& s0);

  const State<T>& state() const { return state_; }
  const VectorX<T>& acceleration() const { return a_; }
  const IntegratorSummary& summary() const { return summary_; }

  /// One step of size options.step_s; throws SimulationError when it cannot be taken.
  ///
  /// Newton on a_{n+1} from the predictor a_{n+1} = a_n. Factorisation policy: the iteration matrix
  /// of the last step is tried again only when it served the last step without a refactorisation
  /// (or, after failures, every 2^k steps, k growing up to 5); otherwise it is formed at the predictor.
  /// Within the step it is reused while each iteration contracts the correction by slow_contraction
  /// or better, and formed afresh at the current iterate when not. A step that still fails is
  /// retried from the predictor with a fresh matrix at every iteration. A step that fails, or whose
  /// local error estimate exceeds local_error_tolerance, is split (split_step), and the following
  /// steps are split too until the estimate allows the full step again. The step ends exactly at
  /// t + step_s either way (the output times stay those asked for).
  void step();

  /// Steps until t_end (within half a step), calling observer after every step. With
  /// IntegratorOptions::derivative_thread, a ceres::Jet run of a system with a Linearisation takes
  /// its values from a double run on a second thread and solves for the derivative parts here.
  void run_until(double t_end, const Observer& observer);

  /// Called after every accepted step or substep with its size and the algorithmic acceleration
  /// its Newmark bases were made with (state() and acceleration() are then the step's end).
  using StepListener = std::function<void(double h, const VectorX<T>& acc_used)>;
  void set_step_listener(StepListener listener) { listener_ = std::move(listener); }
  const VectorX<T>& algorithmic_acceleration() const { return acc_; }

 private:
  // run_until with the values from a double run on a second thread (derivative_thread).
  void run_following(double t_end, const Observer& observer);
  // One step or substep of the double run (h, its end state), its derivative parts solved here.
  void follow(const detail::FollowedStep& e);
  // One step of size h; false (the state unchanged, *why set) when it cannot be taken or when its
  // local error estimate (local_error) exceeds error_limit (infinity: not checked).
  bool advance(double h, double error_limit, std::string* why);
  // The step from state_.t to t1 = state_.t + step_s as substeps step_s / 2^k from k = level >= 1:
  // halved when one fails or its error estimate exceeds local_error_tolerance, doubled after one
  // below 1/8 of it while it stays on the coarser grid. The level reached is where the next step
  // starts (split_level_; back to the full step once a half step's estimate allows it). Throws
  // SimulationError when a substep fails at the finest level (min_step_s).
  void split_step(double t1, int level, std::string why);
  // The finest level k of split_step: step_s / 2^k >= min_step_s (0 when not even k = 1 is).
  int finest_split_level() const;
  // The local error estimate of the converged step h from (q, v, a_) to a1_: max_i
  // |(beta - 1/6) h^2 (a1_i - a_i)| / scale_i on the value parts.
  double local_error(double h) const;
  void note_step(double h);
  // ceres::Jet only, after Newton converged on the value parts: iterations on the derivative parts
  // alone (the values stay those of the double run) until they meet the same tolerance.
  // newton_factor: the Newton matrix to iterate with (null: solver_); own_matrix_first: form one at the
  // converged values first instead (a follower whose leader's matrix could not be handed over).
  void converge_derivatives(double h, const typename System::Solver* newton_factor = nullptr,
                            bool own_matrix_first = false);

  static bool all_finite_vector(const VectorX<T>& x);
  void check_finite(const VectorX<T>& x, const char* what) const;
  std::string failure_text(double t, const std::string& why) const;
  void refactor(const Eigen::VectorXd& q, double cm, double cd, double ck);
  // Before the residual that precedes an iteration matrix: whether that matrix must be exact.
  void begin_tangent(bool exact);
  void form_and_factor(const Eigen::VectorXd& q, double cm, double cd, double ck);
  void solve_in_place(VectorX<T>& r) const;
  // The double vector Newton iterates on: x itself in a double run, its value parts (copied into
  // mirror) in a derivative-scalar run.
  static Eigen::VectorXd& value_buffer(VectorX<T>& x, Eigen::VectorXd& mirror) {
    if constexpr (kIsPlainScalar<T>) {
      return x;
    } else {
      return mirror;
    }
  }
  const Parameters<double>& double_parameters() const {
    if constexpr (kIsPlainScalar<T>) {
      return p_;
    } else {
      return pd_;
    }
  }
  // The Newmark parts of a step of size h that do not depend on a_{n+1}, the algorithmic
  // acceleration rescaled to h first (its value parts then set to *acc_values when given).
  void make_bases(double h, const Eigen::VectorXd* acc_values);
  // One Newton attempt on the step's value parts (a1_ or a1d_); false when it does not converge.
  bool newton(double h, bool full_newton, bool need_factor, bool* refactored);
  // The converged step's checks (state, local error); when they pass, the step becomes the state.
  bool accept_step(double h, double error_limit, bool tried_stale, bool refactored, std::string* why);
  // The value parts of x, without a copy for double.
  static decltype(auto) values_of_cheap(const VectorX<T>& x) {
    if constexpr (kIsPlainScalar<T>) {
      return (x);
    } else {
      return values_of(x);
    }
  }

  template <typename, typename>
  friend class GeneralizedAlpha;  // a derivative run reads its double leader's Newton factorisation

  const System& sys_;
  Parameters<T> p_;
  Parameters<double> pd_;
  IntegratorOptions opt_;
  typename System::Matrix S_;
  typename System::Solver solver_;
  typename detail::TangentCacheOf<System>::type cache_;
  // A derivative-scalar run's matrix at a step's converged values (converge_derivatives).
  std::optional<typename System::Matrix> derivative_matrix_;
  typename System::Solver derivative_solver_;
  typename detail::LinearisationOf<System>::type linearisation_;
  bool factor_valid_ = false;
  bool valid_ = false;
  double am_, af_, gamma_, beta_, da_, cq_, cv_;
  State<T> state_;
  VectorX<T> a_;    // a_n, the true acceleration
  VectorX<T> acc_;  // the algorithmic acceleration of Arnold & Brüls
  // Work vectors of step(), kept to avoid allocations.
  VectorX<T> q_base_, v_base_, acc_base_, a1_, acc1_, q1_, v1_, r_;
  // The value parts' Newton iterates of a derivative-scalar run (unused in a double run, whose
  // iterates are the members above).
  Eigen::VectorXd qd_base_, vd_base_, accd_base_, a1d_, acc1d_, q1d_, v1d_, rd_;
  int stale_backoff_ = 1, steps_until_stale_try_ = 0;
  int split_level_ = 0;  // the next step starts as substeps step_s / 2^split_level_ (0: whole)
  double factor_step_ = 0.0;     // the step size of the factorised iteration matrix
  int factor_generation_ = 0;    // solver_'s factorisations so far
  double acc_step_ = 0.0;        // the step size acc_ belongs to
  double last_residual_ = 0.0;   // the largest |residual| of the last Newton attempt
  double last_estimate_ = -1.0;  // the local error estimate of the last converged step (-1: none)
  IntegratorSummary summary_;
  StepListener listener_;
};

}  // namespace flexid::ancf
