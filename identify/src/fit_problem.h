// The fit's machinery, shared by the beam (fit.cc) and the plate (fit_plate.cc): the layout of the
// unknowns, Hermite sampling of the simulated marker path, the least-squares problem on Jets, the
// starting-value estimates, Ceres, the covariance, and the continuation in time. Internal to identify.
//
// Templated on an experiment-traits type Tr that says how to simulate one experiment:
//   using Experiment, Model;  template <T> using Path (t_s, position_m[i][c], velocity_m_s[i][c])
//   static constexpr int kDim (2: x, y; 3: x, y, z) and const char* kName (for messages)
//   static const auto& spec(const Experiment&)      -> what Model is constructed from
//   template <T> static Path<T> simulate(const Model&, const Experiment&, const ancf::Parameters<T>&)
//   static double youngs_modulus(const Experiment&) / set_youngs_modulus(Experiment&, double E)
//   static const ancf::RayleighDamping& damping(const Experiment&) / damping(Experiment&)
//   static bool has_tip_body(const Experiment&) / tip_mass(..) / set_tip_mass(Experiment&, double)
//   static void validate(const Experiment&)
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <ceres/ceres.h>
#include <ceres/jet.h>

#include "flexid/ancf/errors.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/scalar.h"
#include "flexid/identify/fit.h"

namespace flexid::identify::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr double kBetaUnit = 1.0e-3;  // beta is an unknown in ms: its column is then of the size of alpha's
/// The Jets are seeded with this instead of 1: the integrator's Newton test applies its absolute
/// tolerance to every part, and derivatives of the marker path (of the order of metres per unit)
/// would otherwise need more iterations than the values; the parts are divided by it afterwards.
constexpr double kSeed = 1.0e-2;

/// Where each unknown sits in the parameter vector (-1: not fitted), and its Jet slot when it
/// enters the simulation (E factor, alpha, beta, tip mass factor).
struct Layout {
  int n = 0;
  int s = -1, alpha = -1, beta = -1, t0 = -1, rot = -1, cx = -1, cy = -1, mass = -1;
  int physical = 0;                 // number of Jet slots
  std::vector<int> column_of_slot;  // parameter index of Jet slot k
  int slot_beta = -1, slot_mass = -1;
};

Layout make_layout(const FitOptions& o);

/// Cubic Hermite interpolation on the simulator's output steps: weights of p_i, h v_i, p_i+1,
/// h v_i+1 (here with h folded in) and their time derivatives. Before t_0 the marker rests at p_0.
struct HermiteWeights {
  int i = 0;
  bool before = false;
  double w[4] = {1, 0, 0, 0};
  double dw[4] = {0, 0, 0, 0};
};

HermiteWeights hermite_at(const std::vector<double>& t, double time);

constexpr int kMaxSlots = 4;
template <int D>
using PathParts = Eigen::Matrix<double, D, 1 + kMaxSlots>;

/// The marker at one time from a path: part k of the position (0 the value, 1..N derivatives) and
/// the time derivative of the value; D the number of coordinates (2 or 3).
template <int D, typename Path>
void sample_path(const Path& path, double time, PathParts<D>* parts, Eigen::Matrix<double, D, 1>* dpdt) {
  using T = typename std::decay_t<decltype(path.position_m[0][0])>;
  const int np = 1 + ancf::derivative_count<T>();
  const HermiteWeights hw = hermite_at(path.t_s, time);
  if (hw.before) {
    for (int c = 0; c < D; ++c)
      for (int k = 0; k < np; ++k) (*parts)(c, k) = ancf::part_of(path.position_m[0][c], k);
    dpdt->setZero();
    return;
  }
  const int i = hw.i;
  for (int c = 0; c < D; ++c) {
    for (int k = 0; k < np; ++k)
      (*parts)(c, k) = hw.w[0] * ancf::part_of(path.position_m[i][c], k) +
                       hw.w[1] * ancf::part_of(path.velocity_m_s[i][c], k) +
                       hw.w[2] * ancf::part_of(path.position_m[i + 1][c], k) +
                       hw.w[3] * ancf::part_of(path.velocity_m_s[i + 1][c], k);
    (*dpdt)[c] = hw.dw[0] * ancf::value_of(path.position_m[i][c]) + hw.dw[1] * ancf::value_of(path.velocity_m_s[i][c]) +
                 hw.dw[2] * ancf::value_of(path.position_m[i + 1][c]) +
                 hw.dw[3] * ancf::value_of(path.velocity_m_s[i + 1][c]);
  }
}

/// The measured coordinates of a track: x, y and (when given) z.
inline const std::vector<double>& coordinate(const MeasuredPath& m, int c) {
  return c == 0 ? m.x_m : c == 1 ? m.y_m : m.z_m;
}
/// 3 when the track has z_m, else 2.
inline int track_dimensions(const MeasuredPath& m) { return m.z_m.empty() ? 2 : 3; }

/// The least-squares problem: simulation, interpolation at the frame times, calibration correction.
/// Residuals per frame k: r[d k + c] = (R p_sim + offset)_c - measured_c, c = x, y (and z when the
/// track has z_m, d = 3; else d = 2); R the calibration rotation about world z (it turns x, y only).
template <typename Tr>
class FitProblem {
 public:
  static constexpr int D = Tr::kDim;
  using Experiment = typename Tr::Experiment;
  using Model = typename Tr::Model;
  template <typename T>
  using Path = typename Tr::template Path<T>;

  FitProblem(const Experiment& ex, const MeasuredPath& track, const FitOptions& opt, const Layout& L)
      : ex_(ex), track_(track), opt_(opt), L_(L), dims_(track_dimensions(track)), model_(Tr::spec(ex)),
        nominal_(model_.nominal_parameters()) {}

  const Layout& layout() const { return L_; }
  int dimensions() const { return dims_; }
  int num_residuals() const { return dims_ * static_cast<int>(track_.size()); }
  const Model& model() const { return model_; }
  int double_simulations = 0, jet_simulations = 0, failed_simulations = 0;
  std::string first_failure;

  double time_shift(const double* x) const { return L_.t0 >= 0 ? x[L_.t0] : opt_.initial_time_shift_s; }

  template <typename T>
  ancf::Parameters<T> parameters(const double* x) const {
    ancf::Parameters<T> p;
    p.stiffness_factor = T(x[L_.s]);
    p.alpha_per_s = T(x[L_.alpha]);
    p.beta_s = T(L_.beta >= 0 ? x[L_.beta] * kBetaUnit : nominal_.beta_s);
    p.tip_mass_factor = T(L_.mass >= 0 ? x[L_.mass] : 1.0);
    if constexpr (!ancf::kIsPlainScalar<T>) {
      p.stiffness_factor.v[0] = kSeed;
      p.alpha_per_s.v[1] = kSeed;
      if (L_.slot_beta >= 0) p.beta_s.v[L_.slot_beta] = kBetaUnit * kSeed;
      if (L_.slot_mass >= 0) p.tip_mass_factor.v[L_.slot_mass] = kSeed;
    }
    return p;
  }

  /// The simulated marker path for x, to `duration` (default: to the last frame at x's t0).
  template <typename T>
  Path<T> simulate(const double* x, double duration = -1.0) {
    Experiment ex = ex_;
    const double h = ex.simulation.integrator.step_s;
    ex.simulation.duration_s =
        duration > 0 ? duration : std::max(track_.t_s.back() + std::max(time_shift(x), 0.0), 0.0) + 2 * h;
    (ancf::kIsPlainScalar<T> ? double_simulations : jet_simulations)++;
    return Tr::template simulate<T>(model_, ex, parameters<T>(x));
  }

  /// Residuals (and the row-major Jacobian when J is not null) of a path simulated at x.
  template <typename T>
  void residuals_of(const Path<T>& path, const double* x, double* r, double* J) const {
    const int n = L_.n, d = dims_;
    const double t0 = time_shift(x);
    const double th = L_.rot >= 0 ? x[L_.rot] : 0.0;
    const Eigen::Vector2d c(L_.cx >= 0 ? x[L_.cx] : 0.0, L_.cy >= 0 ? x[L_.cy] : 0.0);
    Eigen::Matrix2d R, dR;
    R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
    dR << -std::sin(th), -std::cos(th), std::cos(th), -std::sin(th);
    PathParts<D> parts;
    Eigen::Matrix<double, D, 1> dpdt;
    for (size_t k = 0; k < track_.size(); ++k) {
      sample_path<D>(path, track_.t_s[k] + t0, &parts, &dpdt);
      const Eigen::Vector2d p = parts.col(0).template head<2>();
      const Eigen::Vector2d q = R * p + c;
      r[d * k] = q[0] - track_.x_m[k];
      r[d * k + 1] = q[1] - track_.y_m[k];
      if constexpr (D == 3)
        if (d == 3) r[d * k + 2] = parts(2, 0) - track_.z_m[k];
      if (!J) continue;
      double* row0 = J + (d * k) * n;
      double* row1 = row0 + n;
      [[maybe_unused]] double* row2 = row1 + n;  // only when d == 3
      std::fill(row0, row0 + d * n, 0.0);
      for (int slot = 0; slot < L_.physical; ++slot) {
        const Eigen::Vector2d dv = R * parts.col(1 + slot).template head<2>() / kSeed;
        row0[L_.column_of_slot[slot]] = dv[0];
        row1[L_.column_of_slot[slot]] = dv[1];
        if constexpr (D == 3)
          if (d == 3) row2[L_.column_of_slot[slot]] = parts(2, 1 + slot) / kSeed;
      }
      if (L_.t0 >= 0) {
        const Eigen::Vector2d dv = R * dpdt.template head<2>();
        row0[L_.t0] = dv[0];
        row1[L_.t0] = dv[1];
        if constexpr (D == 3)
          if (d == 3) row2[L_.t0] = dpdt[2];
      }
      if (L_.rot >= 0) {
        const Eigen::Vector2d dv = dR * p;
        row0[L_.rot] = dv[0];
        row1[L_.rot] = dv[1];
        row0[L_.cx] = 1.0;
        row1[L_.cy] = 1.0;
      }
    }
  }

  template <int N>
  void evaluate_jet(const double* x, double* r, double* J) {
    using Jet = ceres::Jet<double, N>;
    residuals_of(simulate<Jet>(x), x, r, J);
  }

  /// Residuals and, when J is not null, the Jacobian; a cache holds the last point. Throws what
  /// the simulation throws.
  void evaluate(const double* x, double* r, double* J, bool values_only = false) {
    const int m = num_residuals(), n = L_.n;
    const bool same = !cache_x_.empty() && std::equal(x, x + n, cache_x_.begin());
    if (!(same && (cache_has_J_ || !J))) {
      const bool jet = J || (opt_.derivatives_on_trial_steps && !values_only);
      cache_x_.assign(x, x + n);
      cache_has_J_ = false;
      cache_r_.resize(m);
      if (jet) {
        cache_J_.resize(static_cast<size_t>(m) * n);
        switch (L_.physical) {
          case 2: evaluate_jet<2>(x, cache_r_.data(), cache_J_.data()); break;
          case 3: evaluate_jet<3>(x, cache_r_.data(), cache_J_.data()); break;
          case 4: evaluate_jet<4>(x, cache_r_.data(), cache_J_.data()); break;
          default: throw std::logic_error("fit: unexpected number of simulated unknowns");
        }
        cache_has_J_ = true;
      } else {
        residuals_of(simulate<double>(x), x, cache_r_.data(), nullptr);
      }
    }
    std::copy(cache_r_.begin(), cache_r_.end(), r);
    if (J) std::copy(cache_J_.begin(), cache_J_.end(), J);
  }

  /// evaluate() that records a failure instead of throwing (for Ceres).
  bool try_evaluate(const double* x, double* r, double* J) {
    try {
      evaluate(x, r, J);
      return true;
    } catch (const std::exception& e) {
      cache_x_.clear();
      ++failed_simulations;
      if (first_failure.empty()) first_failure = e.what();
      return false;
    }
  }

 private:
  Experiment ex_;
  const MeasuredPath& track_;
  FitOptions opt_;
  Layout L_;
  int dims_;
  Model model_;
  ancf::Parameters<double> nominal_;
  std::vector<double> cache_x_, cache_r_, cache_J_;
  bool cache_has_J_ = false;
};

template <typename Tr>
class SimulationCost : public ceres::CostFunction {
 public:
  explicit SimulationCost(FitProblem<Tr>* problem) : problem_(problem) {
    set_num_residuals(problem->num_residuals());
    mutable_parameter_block_sizes()->push_back(problem->layout().n);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return problem_->try_evaluate(parameters[0], residuals, jacobians ? jacobians[0] : nullptr);
  }

 private:
  FitProblem<Tr>* problem_;
};

// --- helpers defined in fit.cc ---------------------------------------------------------------

/// The slope of ln(peak-to-peak amplitude) of the cycles against time [1/s]; NaN with < 3 cycles.
double amplitude_decay_rate(const std::vector<double>& t, const std::vector<double>& v);
std::string format_number(double v);
std::string termination_name(ceres::TerminationType t);

/// The track's samples with t <= t_end (z too when the track has it).
inline MeasuredPath samples_until(const MeasuredPath& track, double t_end) {
  MeasuredPath p;
  const bool z = !track.z_m.empty();
  for (size_t k = 0; k < track.size() && track.t_s[k] <= t_end; ++k) {
    p.t_s.push_back(track.t_s[k]);
    p.x_m.push_back(track.x_m[k]);
    p.y_m.push_back(track.y_m[k]);
    if (z) p.z_m.push_back(track.z_m[k]);
  }
  return p;
}
/// The samples of the first duration_s of the track.
inline MeasuredPath first_part(const MeasuredPath& track, double duration_s) {
  return samples_until(track, track.t_s[0] + duration_s);
}

/// The checks shared by fit_residuals and the fit: options, tip body, z only for a 3D experiment.
template <typename Tr>
void check_inputs(const typename Tr::Experiment& experiment, const MeasuredPath& track, const FitOptions& options) {
  if (options.fit_tip_mass && !Tr::has_tip_body(experiment))
    throw std::invalid_argument("fit: fit_tip_mass needs a tip body in the experiment");
  if (!track.z_m.empty() && Tr::kDim < 3)
    throw std::invalid_argument(std::string("fit: the track has z_m but the ") + Tr::kName +
                                " moves in the x-y plane (leave z_m empty)");
  if (!track.z_m.empty() && track.z_m.size() != track.size())
    throw std::invalid_argument("fit: the track's t_s and z_m differ in length");
}

template <typename Tr>
void fit_residuals_impl(const typename Tr::Experiment& experiment, const MeasuredPath& track,
                        const FitOptions& options, const Eigen::VectorXd& unknowns, Eigen::VectorXd* r,
                        Eigen::MatrixXd* J) {
  options.validate();
  const Layout L = make_layout(options);
  if (unknowns.size() != L.n) throw std::invalid_argument("fit_residuals: wrong number of unknowns");
  check_inputs<Tr>(experiment, track, options);
  Eigen::VectorXd unit = Eigen::VectorXd::Ones(L.n);
  unit[L.s] = Tr::youngs_modulus(experiment);
  if (L.beta >= 0) unit[L.beta] = kBetaUnit;
  if (L.mass >= 0) unit[L.mass] = Tr::tip_mass(experiment);
  const Eigen::VectorXd x = unknowns.cwiseQuotient(unit);
  FitOptions o = options;
  o.derivatives_on_trial_steps = J != nullptr;
  FitProblem<Tr> problem(experiment, track, o, L);
  const int m = problem.num_residuals();
  r->resize(m);
  if (J) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Jr(m, L.n);
    problem.evaluate(x.data(), r->data(), Jr.data());
    *J = Jr * unit.cwiseInverse().asDiagonal();
  } else {
    problem.evaluate(x.data(), r->data(), nullptr, true);
  }
}

/// One fit of the whole track: starting-value estimates, Ceres, covariance.
template <typename Tr>
FitSummary fit_whole_track(const typename Tr::Experiment& experiment, const MeasuredPath& track,
                           const FitOptions& options) {
  const auto t_start = Clock::now();
  options.validate();
  if (track.x_m.size() != track.size() || track.y_m.size() != track.size())
    throw std::invalid_argument("fit: the track's t_s, x_m and y_m differ in length");
  check_inputs<Tr>(experiment, track, options);
  const int dims = track_dimensions(track);
  for (size_t k = 0; k < track.size(); ++k)
    if (!std::isfinite(track.t_s[k]) || !std::isfinite(track.x_m[k]) || !std::isfinite(track.y_m[k]) ||
        (dims == 3 && !std::isfinite(track.z_m[k])))
      throw std::invalid_argument("fit: sample " + std::to_string(k) + " of the track is not finite");
  for (size_t k = 1; k < track.size(); ++k)
    if (!(track.t_s[k] > track.t_s[k - 1])) throw std::invalid_argument("fit: the track's times must increase");
  const Layout L = make_layout(options);
  if (dims * static_cast<int>(track.size()) <= L.n)
    throw std::invalid_argument("fit: the track has " + std::to_string(track.size()) +
                                " samples, too few for " + std::to_string(L.n) + " unknowns");
  Tr::validate(experiment);

  FitProblem<Tr> problem(experiment, track, options, L);
  const ancf::Parameters<double> nominal = problem.model().nominal_parameters();
  const double E_ref = Tr::youngs_modulus(experiment);
  const double m_ref = Tr::has_tip_body(experiment) ? Tr::tip_mass(experiment) : 0.0;

  std::vector<double> x(L.n, 0.0);
  x[L.s] = 1.0;
  x[L.alpha] = std::max(nominal.alpha_per_s, 0.0);
  if (L.beta >= 0) x[L.beta] = std::max(nominal.beta_s, 0.0) / kBetaUnit;
  if (L.t0 >= 0) x[L.t0] = options.initial_time_shift_s;
  if (L.mass >= 0) x[L.mass] = 1.0;
  const std::vector<double> x_start = x;

  FitSummary sum;
  const int m = problem.num_residuals();
  std::vector<double> r(m);

  auto variance = [](const std::vector<double>& v) {
    double mean = 0, s = 0;
    for (double a : v) mean += a;
    mean /= static_cast<double>(v.size());
    for (double a : v) s += (a - mean) * (a - mean);
    return s;
  };
  // The estimates follow the coordinate that moves most (y unless x moves more; z when it moves most).
  int comp = variance(track.y_m) >= variance(track.x_m) ? 1 : 0;
  if (dims == 3 && variance(track.z_m) > variance(coordinate(track, comp))) comp = 2;
  const std::vector<double>& measured = coordinate(track, comp);
  const double period = mean_crossing_period(track.t_s, measured);
  // The estimates run on the first 4.5 periods of the track (or all of it): shorter simulations,
  // and the least squares only needs a start inside its basin.
  const double head_end = period > 0.0 ? track.t_s.front() + 4.5 * period : track.t_s.back();
  const MeasuredPath head = samples_until(track, head_end);
  const bool use_head = head.size() >= 8 && head.size() + track.size() / 5 < track.size();
  const MeasuredPath& et = use_head ? head : track;
  const std::vector<double>& measured_et = coordinate(et, comp);
  const double period_et = mean_crossing_period(et.t_s, measured_et);
  FitProblem<Tr> est(experiment, et, options, L);
  std::vector<double> re(est.num_residuals());
  if (use_head)
    sum.estimate_log.push_back("estimates on the first " + format_number(et.t_s.back() - et.t_s.front()) +
                               " s of the track");
  // The simulated marker at the frame times (no calibration correction: it starts at zero).
  std::string last_failure;
  auto simulates = [&](const std::vector<double>& xs) {
    try {
      est.evaluate(xs.data(), re.data(), nullptr, true);
      return true;
    } catch (const std::exception& e) {
      last_failure = e.what();
      return false;
    }
  };
  auto simulated_signal = [&](const std::vector<double>& xs, int c) {
    if (!simulates(xs)) throw FitError("fit: the simulation failed at the starting values: " + last_failure);
    std::vector<double> v(et.size());
    const std::vector<double>& mc = coordinate(et, c);
    for (size_t k = 0; k < et.size(); ++k) v[k] = re[dims * k + c] + mc[k];
    return v;
  };

  auto match_period = [&]() {
    if (!(period_et > 0.0)) {
      sum.estimate_log.push_back("E: no oscillation period in the track; E starts at the experiment's");
      return;
    }
    // Secant steps on log(period) against log(E factor), the first with the slope -1/2 of a
    // linear structure (period ~ E^-1/2); gravity and large deflection make the true slope smaller.
    double slope = -0.5, last_ls = 0.0, last_lp = 0.0;
    for (int it = 0; it < 5; ++it) {
      const double ps = mean_crossing_period(et.t_s, simulated_signal(x, comp));
      if (!(ps > 0.0)) break;
      const double ls = std::log(x[L.s]), lp = std::log(ps);
      if (it > 0 && std::abs(ls - last_ls) > 1e-9) {
        const double sl = (lp - last_lp) / (ls - last_ls);
        if (sl < -0.02 && sl > -2.0) slope = sl;
      }
      last_ls = ls;
      last_lp = lp;
      const double step = std::clamp((std::log(period_et) - lp) / slope, -0.7, 0.7);
      sum.estimate_log.push_back("E: period " + format_number(ps) + " s simulated at E factor " +
                                 format_number(x[L.s]) + " vs " + format_number(period_et) + " s measured");
      if (std::abs(lp - std::log(period_et)) < 1.0e-4) break;
      // A step into parameters the simulator cannot run (a soft beam whipping round) is halved.
      const double from = x[L.s];
      double taken = step;
      x[L.s] = from * std::exp(taken);
      for (int half = 0; half < 4 && !simulates(x); ++half) {
        taken *= 0.5;
        x[L.s] = from * std::exp(taken);
      }
      if (!simulates(x)) {
        x[L.s] = from;
        sum.estimate_log.push_back("E: the simulation fails beyond E factor " + format_number(from) + ": " +
                                   last_failure);
        break;
      }
    }
  };
  // Check the start can be simulated at all (a clear error, not a Ceres failure). When it cannot
  // and E is to be estimated, a stiffer start is tried (a soft, undamped beam released straight
  // can whip round beyond what the simulator follows; the period matching then comes back down).
  if (!simulates(x)) {
    const std::string why = last_failure;
    bool ok = false;
    if (options.estimate_youngs_modulus) {
      for (int k = 1; k <= 4 && !ok; ++k) {
        x[L.s] = std::pow(1.25, k);
        ok = simulates(x);
      }
    }
    if (!ok) throw FitError("fit: the simulation failed at the starting values: " + why);
    sum.estimate_log.push_back("E: the simulation failed at the experiment's E (" + why + "); starting from E factor " +
                               format_number(x[L.s]));
  }
  if (options.estimate_youngs_modulus) match_period();

  if (L.t0 >= 0 && options.estimate_time_shift && options.max_time_shift_s > 0.0) {
    const double h = experiment.simulation.integrator.step_s;
    typename Tr::template Path<double> path;
    try {
      path = est.template simulate<double>(x.data(), et.t_s.back() + options.max_time_shift_s + 2 * h);
    } catch (const std::exception& e) {
      throw FitError(std::string("fit: the simulation failed at the starting values: ") + e.what());
    }
    // Least-squares lag search over the first two periods (or the whole track).
    const double window_end = period > 0.0 ? et.t_s.front() + 2.0 * period : et.t_s.back();
    size_t kend = 0;
    while (kend < et.size() && et.t_s[kend] <= window_end) ++kend;
    kend = std::max<size_t>(kend, std::min<size_t>(et.size(), 8));
    PathParts<Tr::kDim> parts;
    Eigen::Matrix<double, Tr::kDim, 1> dpdt;
    auto ssd = [&](double lag) {
      double s = 0;
      for (size_t k = 0; k < kend; ++k) {
        sample_path<Tr::kDim>(path, et.t_s[k] + lag, &parts, &dpdt);
        for (int c = 0; c < dims; ++c) s += std::pow(parts(c, 0) - coordinate(et, c)[k], 2);
      }
      return s;
    };
    const int steps = static_cast<int>(std::ceil(options.max_time_shift_s / h));
    int best = 0;
    double best_v = std::numeric_limits<double>::infinity();
    std::vector<double> vals(2 * steps + 1);
    for (int j = -steps; j <= steps; ++j) {
      vals[j + steps] = ssd(std::clamp(j * h, -options.max_time_shift_s, options.max_time_shift_s));
      if (vals[j + steps] < best_v) best_v = vals[j + steps], best = j;
    }
    double lag = best * h;
    if (best > -steps && best < steps) {
      const double a = vals[best + steps - 1], b = vals[best + steps], c = vals[best + steps + 1];
      const double den = a - 2 * b + c;
      if (den > 0) lag += 0.5 * h * (a - c) / den;
    }
    x[L.t0] = std::clamp(lag, -options.max_time_shift_s, options.max_time_shift_s);
    sum.estimate_log.push_back("time shift: lag search over +-" + format_number(options.max_time_shift_s) +
                               " s -> " + format_number(x[L.t0]) + " s");
    if (options.estimate_youngs_modulus && std::abs(x[L.t0] - x_start[L.t0]) > h) match_period();
  }

  if (options.estimate_alpha) {
    const double lm = amplitude_decay_rate(et.t_s, measured_et);
    const double ls = amplitude_decay_rate(et.t_s, simulated_signal(x, comp));
    if (std::isfinite(lm) && std::isfinite(ls)) {
      // Mass-proportional damping shrinks the envelope as exp(-alpha t / 2).
      x[L.alpha] = std::max(0.0, x[L.alpha] + 2.0 * (ls - lm));
      sum.estimate_log.push_back("alpha: amplitude decay " + format_number(-lm) + " 1/s measured vs " +
                                 format_number(-ls) + " 1/s simulated -> alpha " + format_number(x[L.alpha]));
    } else {
      sum.estimate_log.push_back("alpha: fewer than 3 cycles; alpha starts at the experiment's");
    }
  }
  const std::vector<double> x_initial = x;
  sum.seconds_estimates = seconds_since(t_start);

  // --- least squares ---
  const auto t_ls = Clock::now();
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem cp(po);
  ceres::LossFunction* loss = nullptr;
  if (options.loss == FitOptions::Loss::kHuber) loss = new ceres::HuberLoss(options.loss_scale_m);
  if (options.loss == FitOptions::Loss::kCauchy) loss = new ceres::CauchyLoss(options.loss_scale_m);
  cp.AddResidualBlock(new SimulationCost<Tr>(&problem), loss, x.data());
  cp.SetParameterLowerBound(x.data(), L.s, 1.0e-3);
  cp.SetParameterLowerBound(x.data(), L.alpha, 0.0);
  if (L.beta >= 0) cp.SetParameterLowerBound(x.data(), L.beta, 0.0);
  if (L.mass >= 0) cp.SetParameterLowerBound(x.data(), L.mass, 1.0e-3);
  if (L.t0 >= 0) {
    cp.SetParameterLowerBound(x.data(), L.t0, -options.max_time_shift_s);
    cp.SetParameterUpperBound(x.data(), L.t0, options.max_time_shift_s);
  }
  if (L.rot >= 0) {
    cp.SetParameterLowerBound(x.data(), L.rot, -0.5);
    cp.SetParameterUpperBound(x.data(), L.rot, 0.5);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.minimizer_progress_to_stdout = options.verbose;
  so.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &cp, &cs);
  sum.iterations = cs.num_successful_steps + cs.num_unsuccessful_steps;
  sum.termination = termination_name(cs.termination_type) + ": " + cs.message;
  if (cs.termination_type == ceres::FAILURE || cs.termination_type == ceres::USER_FAILURE) {
    throw FitError("fit: the least squares failed (" + cs.message + ")" +
                   (problem.first_failure.empty() ? "" : "; the simulation failed: " + problem.first_failure));
  }

  // --- at the solution: residuals, Jacobian, covariance ---
  std::vector<double> J(static_cast<size_t>(m) * L.n);
  try {
    problem.evaluate(x.data(), r.data(), J.data());
  } catch (const std::exception& e) {
    throw FitError(std::string("fit: the simulation failed at the solution: ") + e.what());
  }
  double ss = 0;
  for (double v : r) ss += v * v;
  sum.residuals = m;
  sum.rms_residual_m = std::sqrt(ss / m);
  sum.residual_std_m = std::sqrt(ss / std::max(1, m - L.n));
  sum.x_fit_m.resize(track.size());
  sum.y_fit_m.resize(track.size());
  if (dims == 3) sum.z_fit_m.resize(track.size());
  for (size_t k = 0; k < track.size(); ++k) {
    sum.x_fit_m[k] = r[dims * k] + track.x_m[k];
    sum.y_fit_m[k] = r[dims * k + 1] + track.y_m[k];
    if (dims == 3) sum.z_fit_m[k] = r[dims * k + 2] + track.z_m[k];
  }
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(J.data(), m, L.n);
  Eigen::MatrixXd Js = Jm;
  Eigen::VectorXd colnorm = Js.colwise().norm().transpose();
  bool zero_column = false;
  for (int j = 0; j < L.n; ++j) {
    if (colnorm[j] > 0) {
      Js.col(j) /= colnorm[j];
    } else {
      zero_column = true;
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  sum.reciprocal_condition = zero_column || !(sv[0] > 0) ? 0.0 : std::pow(sv[sv.size() - 1] / sv[0], 2);
  bool rank_ok = sum.reciprocal_condition >= options.min_reciprocal_condition;

  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(L.n, L.n, std::numeric_limits<double>::quiet_NaN());
  if (rank_ok) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.min_reciprocal_condition_number = 1e-14;
    co.num_threads = 1;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
    if (cov.Compute(blocks, &cp)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Cr(L.n, L.n);
      cov.GetCovarianceBlock(x.data(), x.data(), Cr.data());
      C = Cr * (sum.residual_std_m * sum.residual_std_m);
    } else {
      rank_ok = false;
    }
  }
  // To SI units.
  Eigen::VectorXd unit = Eigen::VectorXd::Ones(L.n);
  unit[L.s] = E_ref;
  if (L.beta >= 0) unit[L.beta] = kBetaUnit;
  if (L.mass >= 0) unit[L.mass] = m_ref;
  sum.covariance = unit.asDiagonal() * C * unit.asDiagonal();

  auto add = [&](const std::string& name, int i) {
    if (i < 0) return;
    FitParameter p;
    p.name = name;
    p.start = x_start[i] * unit[i];
    p.initial = x_initial[i] * unit[i];
    p.value = x[i] * unit[i];
    p.std = std::sqrt(sum.covariance(i, i));
    sum.parameters.push_back(p);
  };
  add("youngs_modulus_pa", L.s);
  add("alpha_per_s", L.alpha);
  add("beta_s", L.beta);
  add("time_shift_s", L.t0);
  add("rotation_rad", L.rot);
  add("offset_x_m", L.cx);
  add("offset_y_m", L.cy);
  add("tip_mass_kg", L.mass);
  sum.youngs_modulus_pa = x[L.s] * E_ref;
  sum.youngs_modulus_std_pa = std::sqrt(sum.covariance(L.s, L.s));
  sum.alpha_per_s = x[L.alpha];
  sum.alpha_std_per_s = std::sqrt(sum.covariance(L.alpha, L.alpha));
  sum.time_shift_s = problem.time_shift(x.data());
  sum.correlation_e_alpha = sum.covariance(L.s, L.alpha) / std::sqrt(sum.covariance(L.s, L.s) * sum.covariance(L.alpha, L.alpha));

  std::string undetermined;
  if (rank_ok) {
    for (const FitParameter& p : sum.parameters) {
      const bool relative = p.name == "youngs_modulus_pa" || p.name == "tip_mass_kg";
      if ((relative && !(p.std <= options.max_relative_std * std::abs(p.value))) ||
          (p.name == "alpha_per_s" &&
           !(p.std <= std::max(options.max_relative_std * std::abs(p.value), options.alpha_std_floor_per_s))) ||
          !std::isfinite(p.std)) {
        undetermined = p.name;
        break;
      }
    }
  }
  sum.converged = cs.termination_type == ceres::CONVERGENCE && rank_ok && undetermined.empty();
  if (cs.termination_type != ceres::CONVERGENCE) {
    sum.warning = "the fit did not converge: " + cs.message;
  } else if (!rank_ok) {
    // The unknown that dominates the least-determined direction.
    const Eigen::VectorXd v = svd.matrixV().col(L.n - 1);
    Eigen::Index worst = 0;
    v.cwiseAbs().maxCoeff(&worst);
    sum.warning = "the covariance is rank-deficient (reciprocal condition " + format_number(sum.reciprocal_condition) +
                  "): " + sum.parameters[static_cast<size_t>(worst)].name +
                  " is not determined by this track (too short, or unknowns that trade off)";
  }
  if (sum.warning.empty() && !undetermined.empty()) {
    const FitParameter* p = sum.find(undetermined);
    sum.warning = undetermined + " is not determined by this track (" + format_number(p->value) + " +- " +
                  format_number(p->std) + "): too short, or too little motion";
  }
  if (problem.failed_simulations > 0)
    sum.estimate_log.push_back(std::to_string(problem.failed_simulations) +
                               " trial steps were rejected because the simulation failed: " + problem.first_failure);
  sum.double_simulations = problem.double_simulations + est.double_simulations;
  sum.jet_simulations = problem.jet_simulations;
  sum.failed_simulations = problem.failed_simulations;
  sum.seconds_least_squares = seconds_since(t_ls);
  sum.seconds_total = seconds_since(t_start);
  sum.dimensions = dims;
  return sum;
}

/// The fit with continuation in time (FitOptions::continuation_window_s).
template <typename Tr>
FitSummary fit_with_continuation(const typename Tr::Experiment& experiment, const MeasuredPath& track,
                                 const FitOptions& options) {
  options.validate();
  const double window = options.continuation_window_s;
  const double span = track.size() > 1 ? track.t_s.back() - track.t_s.front() : 0.0;
  if (!(window > 0.0) || span <= 1.5 * window) return fit_whole_track<Tr>(experiment, track, options);
  const auto t_start = Clock::now();
  typename Tr::Experiment start = experiment;
  FitOptions stage = options;
  stage.continuation_window_s = 0.0;
  std::vector<std::string> log;
  int doubles = 0, jets = 0, failed = 0;
  for (double w = window; w < span / 1.5; w *= 2.0) {
    FitSummary s;
    try {
      s = fit_whole_track<Tr>(start, first_part(track, w), stage);
    } catch (const std::exception& e) {
      log.push_back("continuation: the first " + std::to_string(w) + " s could not be fitted (" + e.what() +
                    "); going on from the last start");
      continue;
    }
    doubles += s.double_simulations;
    jets += s.jet_simulations;
    failed += s.failed_simulations;
    for (const auto& l : s.estimate_log) log.push_back(l);
    std::ostringstream m;
    m << "continuation: first " << w << " s of the track: E " << s.youngs_modulus_pa << " Pa, alpha "
      << s.alpha_per_s << " 1/s, t0 " << s.time_shift_s << " s";
    log.push_back(m.str());
    Tr::set_youngs_modulus(start, s.youngs_modulus_pa);
    Tr::damping(start).alpha_per_s = s.alpha_per_s;
    if (const FitParameter* b = s.find("beta_s")) Tr::damping(start).beta_s = b->value;
    if (const FitParameter* mt = s.find("tip_mass_kg"); mt && Tr::has_tip_body(start)) Tr::set_tip_mass(start, mt->value);
    stage.initial_time_shift_s = s.time_shift_s;
    stage.estimate_youngs_modulus = stage.estimate_alpha = stage.estimate_time_shift = false;
  }
  FitSummary out = fit_whole_track<Tr>(start, track, stage);
  // Report the user's starting values, and the work of every stage.
  for (FitParameter& p : out.parameters) {
    if (p.name == "youngs_modulus_pa") p.start = Tr::youngs_modulus(experiment);
    if (p.name == "alpha_per_s") p.start = Tr::damping(experiment).alpha_per_s;
    if (p.name == "beta_s") p.start = Tr::damping(experiment).beta_s;
    if (p.name == "time_shift_s") p.start = options.initial_time_shift_s;
    if (p.name == "tip_mass_kg" && Tr::has_tip_body(experiment)) p.start = Tr::tip_mass(experiment);
  }
  log.insert(log.end(), out.estimate_log.begin(), out.estimate_log.end());
  out.estimate_log = log;
  out.double_simulations += doubles;
  out.jet_simulations += jets;
  out.failed_simulations += failed;
  out.seconds_total = std::chrono::duration<double>(Clock::now() - t_start).count();
  return out;
}

}  // namespace flexid::identify::detail
