// The definitions of generalized_alpha.h's integrator; the instantiations for every structure model
// and scalar are in simulate_beam.cc and simulate_plate.cc. Internal to ancf.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <thread>
#include <utility>

#include "flexid/ancf/errors.h"
#include "flexid/ancf/generalized_alpha.h"

namespace flexid::ancf {

namespace detail {
// The value parts of a derivative-scalar vector set to `values`.
template <typename T>
void set_values(VectorX<T>* x, const Eigen::VectorXd& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i) (*x)[i].a = values[i];
}
}  // namespace detail

template <typename System, typename T>
GeneralizedAlpha<System, T>::GeneralizedAlpha(const System& system, const Parameters<T>& parameters, const IntegratorOptions& options)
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

template <typename System, typename T>
void GeneralizedAlpha<System, T>::initialize(const State<T>& s0) {
  state_ = s0;
  const int n = sys_.num_dofs();
  a_ = VectorX<T>::Zero(n);
  sys_.residual(state_.q, state_.v, a_, p_, &r_);
  ++summary_.residual_evaluations;
  check_finite(r_, "initial forces");
  refactor(values_of(state_.q), 1.0, 0.0, 0.0);
  solve_in_place(r_);
  a_ = -r_;
  if constexpr (!kIsPlainScalar<T>) {
    // The residual is linear in a with the matrix just factorised, but its T parts (a tip mass
    // factor in M(q)) are not in that matrix: refine so that the derivative parts of a0 converge.
    // The value parts are the double run's: only the derivative parts are corrected.
    for (int it = 0; it < 3; ++it) {
      sys_.residual(state_.q, state_.v, a_, p_, &r_);
      ++summary_.residual_evaluations;
      ++summary_.jet_residual_evaluations;
      solve_in_place(r_);
      for (Eigen::Index i = 0; i < r_.size(); ++i) r_[i].a = 0.0;
      a_ -= r_;
    }
  }
  acc_ = a_;
  factor_valid_ = false;  // that was the mass matrix, not the iteration matrix
  stale_backoff_ = 1;
  steps_until_stale_try_ = 0;
  split_level_ = 0;
  acc_step_ = opt_.step_s;
  valid_ = true;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::step() {
  if (!valid_) throw std::logic_error("GeneralizedAlpha: step() before initialize()");
  const double t1 = state_.t + opt_.step_s;
  std::string why;
  const double limit = opt_.local_error_tolerance;
  last_estimate_ = -1.0;
  if (split_level_ > 0 || !advance(opt_.step_s, limit, &why)) {
    if (last_estimate_ > limit) ++summary_.rejected_substeps;
    split_step(t1, std::max(split_level_, 1), std::move(why));
    state_.t = t1;  // the output times stay those asked for
    ++summary_.substepped_steps;
  }
  ++summary_.steps;
}

template <typename System, typename T>
int GeneralizedAlpha<System, T>::finest_split_level() const {
  int level = 0;
  while (level < 40 && std::ldexp(opt_.step_s, -(level + 1)) >= opt_.min_step_s) ++level;
  return level;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::split_step(double t1, int level, std::string why) {
  const int finest = finest_split_level();
  const double tol = opt_.local_error_tolerance;
  long long done = 0;  // substeps of step_s / 2^level taken
  while (level <= finest && done < (1LL << level)) {
    const double h = std::ldexp(opt_.step_s, -level);
    last_estimate_ = -1.0;
    if (advance(h, tol, &why)) {
      ++summary_.substeps;
      summary_.max_local_error = std::max(summary_.max_local_error, last_estimate_);
      ++done;
      if (done % 2 == 0 && 8.0 * last_estimate_ <= tol) {  // the estimate grows as h^3
        --level;
        done /= 2;
      }
      continue;
    }
    if (last_estimate_ > tol) ++summary_.rejected_substeps;
    ++level;
    done *= 2;
  }
  split_level_ = level;  // where the next step starts (0: the full step again)
  if (level <= finest) return;
  std::ostringstream w;
  w << why << " (also in substeps down to " << std::ldexp(opt_.step_s, -finest) << " s, the smallest above min_step_s = "
    << opt_.min_step_s << " s, at t = " << state_.t << " s)";
  throw SimulationError(failure_text(t1, w.str()), state_.t);
}

template <typename System, typename T>
double GeneralizedAlpha<System, T>::local_error(double h) const {
  const Eigen::VectorXd& scale = sys_.coordinate_scale();
  const double c = std::abs(beta_ - 1.0 / 6.0) * h * h;
  double e = 0.0;
  for (Eigen::Index i = 0; i < a1_.size(); ++i) e = std::max(e, c * std::abs(value_of(a1_[i]) - value_of(a_[i])) / scale[i]);
  return e;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::note_step(double h) {
  summary_.smallest_step_s = summary_.smallest_step_s > 0.0 ? std::min(summary_.smallest_step_s, h) : h;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::run_until(double t_end, const Observer& observer) {
  if constexpr (!kIsPlainScalar<T>) {
    if (opt_.derivative_thread && std::thread::hardware_concurrency() >= 2) {
      run_following(t_end, observer);
      return;
    }
  }
  while (state_.t < t_end - 0.5 * opt_.step_s) {
    step();
    if (observer) observer(state_, a_);
  }
}

template <typename System, typename T>
bool GeneralizedAlpha<System, T>::advance(double h, double error_limit, std::string* why) {
  if (h != factor_step_) factor_valid_ = false;
  make_bases(h, nullptr);
  if constexpr (!kIsPlainScalar<T>) {
    qd_base_ = values_of(q_base_);
    vd_base_ = values_of(v_base_);
    accd_base_ = values_of(acc_base_);
  }
  bool try_stale = opt_.reuse_factorization && !opt_.refactor_every_step && factor_valid_ &&
                   steps_until_stale_try_ <= 0;
  if (steps_until_stale_try_ > 0) --steps_until_stale_try_;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool full_newton = attempt == 1 || !opt_.reuse_factorization;
    bool refactored = false;
    if (newton(h, full_newton, /*need_factor=*/full_newton || !try_stale, &refactored)) {
      if constexpr (!kIsPlainScalar<T>) {
        a1_ = a_;  // the derivative parts' predictor: the last acceleration's
        detail::set_values(&a1_, a1d_);
        converge_derivatives(h);
      }
      acc1_ = acc_base_ + da_ * a1_;
      q1_ = q_base_ + (h * h * beta_) * acc1_;
      v1_ = v_base_ + (h * gamma_) * acc1_;
      return accept_step(h, error_limit, try_stale && attempt == 0, refactored, why);
    }
    factor_valid_ = false;
    try_stale = false;
    if (full_newton) {
      std::ostringstream w;
      w << "Newton did not converge in " << opt_.max_newton_iterations << " iterations (largest residual "
        << last_residual_ << ")";
      *why = w.str();
      return false;
    }
  }
  return false;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::make_bases(double h, const Eigen::VectorXd* acc_values) {
  if (h != acc_step_) {
    // The algorithmic acceleration leads the true one by a fixed fraction of the step
    // (acc_n = a(t_n + (alpha_m - alpha_f) h) + O(h^2)): rescale that lead to the new step, or a change of
    // step costs the method its second order.
    acc_ = a_ + (h / acc_step_) * (acc_ - a_);
    acc_step_ = h;
  }
  if constexpr (!kIsPlainScalar<T>) {
    if (acc_values) detail::set_values(&acc_, *acc_values);
  }
  // Newmark parts that do not depend on a_{n+1}.
  q_base_ = state_.q + h * state_.v + (h * h * (0.5 - beta_)) * acc_;
  v_base_ = state_.v + (h * (1.0 - gamma_)) * acc_;
  acc_base_ = (af_ * a_ - am_ * acc_) / (1.0 - am_);
}

template <typename System, typename T>
bool GeneralizedAlpha<System, T>::newton(double h, bool full_newton, bool need_factor, bool* refactored) {
  // Newton iterates on value parts (double) in every run: a derivative-scalar run takes the double
  // run's iterations, and its derivative parts are solved for once the values have converged.
  const double cq = h * h * beta_ * da_, cv = h * gamma_ * da_;
  const Eigen::VectorXd& q_base = value_buffer(q_base_, qd_base_);
  const Eigen::VectorXd& v_base = value_buffer(v_base_, vd_base_);
  const Eigen::VectorXd& acc_base = value_buffer(acc_base_, accd_base_);
  Eigen::VectorXd& a1 = value_buffer(a1_, a1d_);
  Eigen::VectorXd& acc1 = value_buffer(acc1_, acc1d_);
  Eigen::VectorXd& q1 = value_buffer(q1_, q1d_);
  Eigen::VectorXd& v1 = value_buffer(v1_, v1d_);
  Eigen::VectorXd& r = value_buffer(r_, rd_);
  const Parameters<double>& p = double_parameters();
  const Eigen::VectorXd& scale = sys_.coordinate_scale();
  a1 = values_of_cheap(a_);  // predictor: the last acceleration
  double last_err = 0.0;
  for (int it = 0; it < opt_.max_newton_iterations; ++it) {
    acc1 = acc_base + da_ * a1;
    q1 = q_base + (h * h * beta_) * acc1;
    v1 = v_base + (h * gamma_) * acc1;
    const bool factor_now = need_factor || full_newton;
    // The step's first matrix may reuse cached tangent parts; later ones are exact.
    if (factor_now) begin_tangent(/*exact=*/full_newton || it > 0);
    if constexpr (detail::HasResidualWithTangents<System>::value) {
      if (factor_now) {
        sys_.residual_with_tangents(q1, v1, a1, p, &cache_, &r);
      } else {
        sys_.residual(q1, v1, a1, p, &r);
      }
    } else {
      sys_.residual(q1, v1, a1, p, &r);
    }
    ++summary_.residual_evaluations;
    if (!r.allFinite()) return false;
    last_residual_ = r.cwiseAbs().maxCoeff();
    if (factor_now) {
      form_and_factor(q1, 1.0, cv, cq);
      factor_step_ = h;
      need_factor = false;
      *refactored = true;
    }
    solver_.solve_in_place(r);
    a1 -= r;
    ++summary_.newton_iterations;
    double err = 0.0;
    for (Eigen::Index i = 0; i < r.size(); ++i) err = std::max(err, cq * std::abs(r[i]) / (opt_.tolerance * scale[i]));
    if (!std::isfinite(err) || !r.allFinite()) return false;
    const double theta = it > 0 ? err / last_err : 1.0;
    if (err <= 1.0 || (it > 0 && theta < 1.0 && err * theta / (1.0 - theta) <= 1.0)) {
      summary_.max_correction = std::max(summary_.max_correction, err);
      return true;
    }
    if (it > 0 && theta > opt_.slow_contraction) need_factor = true;
    last_err = err;
  }
  return false;
}

template <typename System, typename T>
bool GeneralizedAlpha<System, T>::accept_step(double h, double error_limit, bool tried_stale, bool refactored,
                                              std::string* why) {
  if (std::string bad = sys_.check_state(values_of_cheap(q1_)); !bad.empty()) {
    factor_valid_ = false;
    *why = std::move(bad);
    return false;
  }
  if (std::isfinite(error_limit)) {
    last_estimate_ = local_error(h);
    if (last_estimate_ > error_limit) {
      std::ostringstream w;
      w << "local error estimate " << last_estimate_ << " above local_error_tolerance " << error_limit;
      *why = w.str();
      return false;
    }
  }
  note_step(h);
  std::swap(acc_, acc1_);  // acc1_ keeps the acceleration the bases used (for the listener)
  std::swap(state_.q, q1_);
  std::swap(state_.v, v1_);
  std::swap(a_, a1_);
  state_.t += h;
  if (listener_) listener_(h, acc1_);
  if (tried_stale) {
    if (refactored) {  // the old matrix did not serve: back off before trying one again
      stale_backoff_ = std::min(2 * stale_backoff_, 32);
      steps_until_stale_try_ = stale_backoff_;
    } else {
      stale_backoff_ = 1;
    }
  }
  return true;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::converge_derivatives(double h, const typename System::Solver* newton_factor,
                                                        bool own_matrix_first) {
  // The derivative parts d of a_{n+1} solve the step's residual linearised at the converged values,
  // J d = -(dR/dp + dR/d(state_n) d(state_n)), iterated from the last acceleration's d until a
  // correction is within Newton's tolerance (a looser rule, the correction times its contraction,
  // moved a fit's optimum by a tenth of its statistical std). A system with a Linearisation gives its
  // element forces' tangents at the converged values once: the residuals' derivative parts come from
  // them, and so does a matrix there (apart from Newton's, which the next step may reuse as the double
  // run does), with which d converges in one correction and its check. Otherwise d is iterated with
  // Newton's matrix, formed at the step's first iterate or steps before, and a matrix is formed at the
  // converged values where that contracts slowly.
  const typename System::Solver& newton_solver = newton_factor ? *newton_factor : solver_;
  const Eigen::VectorXd& scale = sys_.coordinate_scale();
  const double cq = h * h * beta_ * da_, cv = h * gamma_ * da_;
  const int nd = derivative_count<T>();
  double last_err = 0.0;
  bool own_matrix = false;
  auto form_own_matrix = [&](auto tangents) {
    if (!derivative_matrix_) derivative_matrix_.emplace(sys_.make_matrix());
    if constexpr (std::is_same_v<decltype(tangents), std::nullptr_t>) {
      sys_.iteration_matrix(values_of(q1_), 1.0, cv, cq, pd_, 1.0, &*derivative_matrix_);
    } else {
      sys_.iteration_matrix(values_of(q1_), 1.0, cv, cq, pd_, 1.0, tangents, &*derivative_matrix_);
    }
    if (!derivative_solver_.factorize(*derivative_matrix_))
      throw SimulationError(failure_text(state_.t, "singular iteration matrix"), state_.t);
    ++summary_.factorizations;
    own_matrix = true;
  };
  for (int it = 0; it < opt_.max_newton_iterations; ++it) {
    acc1_ = acc_base_ + da_ * a1_;
    q1_ = q_base_ + (h * h * beta_) * acc1_;
    v1_ = v_base_ + (h * gamma_) * acc1_;
    if constexpr (detail::LinearisationOf<System>::kPresent) {
      if (it == 0) {  // the values stay: so do the tangents
        sys_.linearise(values_of(q1_), &linearisation_);
        form_own_matrix(&linearisation_.tangents);
      }
      sys_.residual(q1_, v1_, a1_, p_, linearisation_, &r_);
    } else {
      if (it == 0 && own_matrix_first) form_own_matrix(nullptr);
      sys_.residual(q1_, v1_, a1_, p_, &r_);
    }
    ++summary_.residual_evaluations;
    ++summary_.jet_residual_evaluations;
    Eigen::MatrixXd parts = parts_of(r_);
    Eigen::MatrixXd d = parts.rightCols(nd);  // the values have converged: correct the derivative parts only
    if (own_matrix) {
      derivative_solver_.solve_in_place(d);
    } else {
      newton_solver.solve_in_place(d);
    }
    parts.col(0).setZero();
    parts.rightCols(nd) = d;
    double err = 0.0;
    for (Eigen::Index i = 0; i < d.rows(); ++i)
      err = std::max(err, cq * d.row(i).cwiseAbs().maxCoeff() / (opt_.tolerance * scale[i]));
    a1_ -= from_parts<T>(parts);
    if (!(err > 1.0)) return;
    if (it > 0 && !own_matrix && err > opt_.slow_contraction * last_err) form_own_matrix(nullptr);
    last_err = err;
  }
}

template <typename System, typename T>
bool GeneralizedAlpha<System, T>::all_finite_vector(const VectorX<T>& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!all_finite(x[i])) return false;
  return true;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::check_finite(const VectorX<T>& x, const char* what) const {
  if (!all_finite_vector(x)) throw SimulationError(failure_text(state_.t, std::string(what) + " are not finite"), state_.t);
}

template <typename System, typename T>
std::string GeneralizedAlpha<System, T>::failure_text(double t, const std::string& why) const {
  std::ostringstream s;
  s << "simulation failed at t = " << t << " s (step " << summary_.steps + 1 << " of " << opt_.step_s << " s): " << why;
  return s.str();
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::refactor(const Eigen::VectorXd& q, double cm, double cd, double ck) {
  begin_tangent(true);
  form_and_factor(q, cm, cd, ck);
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::begin_tangent(bool exact) {
  if (exact) cache_.invalidate();
  cache_.max_age = opt_.tangent_reuse_steps;
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::form_and_factor(const Eigen::VectorXd& q, double cm, double cd, double ck) {
  if constexpr (detail::TangentCacheOf<System>::kPresent) {
    sys_.iteration_matrix(q, cm, cd, ck, pd_, 1.0, &cache_, &S_);
  } else {
    sys_.iteration_matrix(q, cm, cd, ck, pd_, 1.0, &S_);
  }
  factor_valid_ = solver_.factorize(S_);
  ++summary_.factorizations;
  ++factor_generation_;
  if (!factor_valid_) throw SimulationError(failure_text(state_.t, "singular iteration matrix"), state_.t);
}

template <typename System, typename T>
void GeneralizedAlpha<System, T>::solve_in_place(VectorX<T>& r) const {
  if constexpr (kIsPlainScalar<T>) {
    solver_.solve_in_place(r);
  } else {
    Eigen::MatrixXd b = parts_of(r);
    solver_.solve_in_place(b);
    r = from_parts<T>(b);
  }
}

}  // namespace flexid::ancf

#include "derivative_follower.h"  // run_following and follow: GeneralizedAlpha's derivative thread
