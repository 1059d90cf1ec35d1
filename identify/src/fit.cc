#include "flexid/identify/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Eigen/SVD>
#include <ceres/ceres.h>
#include <ceres/jet.h>

#include "flexid/ancf/errors.h"

namespace flexid::identify {

namespace {

using ancf::CantileverExperiment;
using ancf::CantileverModel;
using ancf::MarkerPath;
using ancf::Parameters;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

Layout make_layout(const FitOptions& o) {
  Layout L;
  L.s = L.n++;
  L.alpha = L.n++;
  L.column_of_slot = {L.s, L.alpha};
  if (o.fit_beta) {
    L.beta = L.n++;
    L.slot_beta = static_cast<int>(L.column_of_slot.size());
    L.column_of_slot.push_back(L.beta);
  }
  if (o.fit_time_shift) L.t0 = L.n++;
  if (o.fit_calibration) {
    L.rot = L.n++;
    L.cx = L.n++;
    L.cy = L.n++;
  }
  if (o.fit_tip_mass) {
    L.mass = L.n++;
    L.slot_mass = static_cast<int>(L.column_of_slot.size());
    L.column_of_slot.push_back(L.mass);
  }
  L.physical = static_cast<int>(L.column_of_slot.size());
  return L;
}

/// Cubic Hermite interpolation on the simulator's output steps: weights of p_i, h v_i, p_i+1,
/// h v_i+1 (here with h folded in) and their time derivatives. Before t_0 the marker rests at p_0.
struct HermiteWeights {
  int i = 0;
  bool before = false;
  double w[4] = {1, 0, 0, 0};
  double dw[4] = {0, 0, 0, 0};
};

HermiteWeights hermite_at(const std::vector<double>& t, double time) {
  HermiteWeights hw;
  const int n = static_cast<int>(t.size());
  if (n < 2 || time <= t[0]) {
    hw.before = true;
    return hw;
  }
  const double h0 = t[1] - t[0];
  int i = static_cast<int>(std::floor((time - t[0]) / h0));
  i = std::clamp(i, 0, n - 2);
  while (i > 0 && t[i] > time) --i;
  while (i < n - 2 && t[i + 1] < time) ++i;
  const double h = t[i + 1] - t[i];
  const double u = std::clamp((time - t[i]) / h, 0.0, 1.0);
  const double u2 = u * u, u3 = u2 * u;
  hw.i = i;
  hw.w[0] = 2 * u3 - 3 * u2 + 1;
  hw.w[1] = (u3 - 2 * u2 + u) * h;
  hw.w[2] = -2 * u3 + 3 * u2;
  hw.w[3] = (u3 - u2) * h;
  hw.dw[0] = (6 * u2 - 6 * u) / h;
  hw.dw[1] = 3 * u2 - 4 * u + 1;
  hw.dw[2] = (-6 * u2 + 6 * u) / h;
  hw.dw[3] = 3 * u2 - 2 * u;
  return hw;
}

constexpr int kMaxSlots = 4;
using PathParts = Eigen::Matrix<double, 2, 1 + kMaxSlots>;

/// The marker at one time from a path: part k of the position (0 the value, 1..N derivatives) and
/// the time derivative of the value.
template <typename T>
void sample_path(const MarkerPath<T>& path, double time, PathParts* parts,
                 Eigen::Vector2d* dpdt) {
  const int np = 1 + ancf::derivative_count<T>();
  const HermiteWeights hw = hermite_at(path.t_s, time);
  if (hw.before) {
    for (int c = 0; c < 2; ++c)
      for (int k = 0; k < np; ++k) (*parts)(c, k) = ancf::part_of(path.position_m[0][c], k);
    dpdt->setZero();
    return;
  }
  const int i = hw.i;
  for (int c = 0; c < 2; ++c) {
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

/// The least-squares problem: simulation, interpolation at the frame times, calibration correction.
class FitProblem {
 public:
  FitProblem(const CantileverExperiment& ex, const MeasuredPath& track, const FitOptions& opt, const Layout& L)
      : ex_(ex), track_(track), opt_(opt), L_(L), model_(ex.beam), nominal_(model_.nominal_parameters()) {}

  const Layout& layout() const { return L_; }
  int num_residuals() const { return 2 * static_cast<int>(track_.size()); }
  const CantileverModel& model() const { return model_; }
  int double_simulations = 0, jet_simulations = 0, failed_simulations = 0;
  std::string first_failure;

  double time_shift(const double* x) const { return L_.t0 >= 0 ? x[L_.t0] : opt_.initial_time_shift_s; }

  template <typename T>
  Parameters<T> parameters(const double* x) const {
    Parameters<T> p;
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
  MarkerPath<T> simulate(const double* x, double duration = -1.0) {
    CantileverExperiment ex = ex_;
    const double h = ex.simulation.integrator.step_s;
    ex.simulation.duration_s =
        duration > 0 ? duration : std::max(track_.t_s.back() + std::max(time_shift(x), 0.0), 0.0) + 2 * h;
    (ancf::kIsPlainScalar<T> ? double_simulations : jet_simulations)++;
    return ancf::simulate_marker<T>(model_, ex, parameters<T>(x));
  }

  /// Residuals (and the row-major Jacobian when J is not null) of a path simulated at x.
  template <typename T>
  void residuals_of(const MarkerPath<T>& path, const double* x, double* r, double* J) const {
    const int n = L_.n;
    const double t0 = time_shift(x);
    const double th = L_.rot >= 0 ? x[L_.rot] : 0.0;
    const Eigen::Vector2d c(L_.cx >= 0 ? x[L_.cx] : 0.0, L_.cy >= 0 ? x[L_.cy] : 0.0);
    Eigen::Matrix2d R, dR;
    R << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
    dR << -std::sin(th), -std::cos(th), std::cos(th), -std::sin(th);
    PathParts parts;
    Eigen::Vector2d dpdt;
    for (size_t k = 0; k < track_.size(); ++k) {
      sample_path(path, track_.t_s[k] + t0, &parts, &dpdt);
      const Eigen::Vector2d p = parts.col(0);
      const Eigen::Vector2d q = R * p + c;
      r[2 * k] = q[0] - track_.x_m[k];
      r[2 * k + 1] = q[1] - track_.y_m[k];
      if (!J) continue;
      double* row0 = J + (2 * k) * n;
      double* row1 = row0 + n;
      std::fill(row0, row0 + 2 * n, 0.0);
      for (int slot = 0; slot < L_.physical; ++slot) {
        const Eigen::Vector2d d = R * parts.col(1 + slot) / kSeed;
        row0[L_.column_of_slot[slot]] = d[0];
        row1[L_.column_of_slot[slot]] = d[1];
      }
      if (L_.t0 >= 0) {
        const Eigen::Vector2d d = R * dpdt;
        row0[L_.t0] = d[0];
        row1[L_.t0] = d[1];
      }
      if (L_.rot >= 0) {
        const Eigen::Vector2d d = dR * p;
        row0[L_.rot] = d[0];
        row1[L_.rot] = d[1];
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
  CantileverExperiment ex_;
  const MeasuredPath& track_;
  FitOptions opt_;
  Layout L_;
  CantileverModel model_;
  Parameters<double> nominal_;
  std::vector<double> cache_x_, cache_r_, cache_J_;
  bool cache_has_J_ = false;
};

class SimulationCost : public ceres::CostFunction {
 public:
  explicit SimulationCost(FitProblem* problem) : problem_(problem) {
    set_num_residuals(problem->num_residuals());
    mutable_parameter_block_sizes()->push_back(problem->layout().n);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return problem_->try_evaluate(parameters[0], residuals, jacobians ? jacobians[0] : nullptr);
  }

 private:
  FitProblem* problem_;
};

// --- starting values -------------------------------------------------------------------------

struct Crossings {
  std::vector<double> t;    // interpolated upward crossing times of the mean
  std::vector<size_t> idx;  // the sample index just after each
};

Crossings upward_crossings(const std::vector<double>& t, const std::vector<double>& v) {
  Crossings c;
  const size_t n = v.size();
  if (n < 4) return c;
  double mean = 0.0, var = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(n);
  for (double x : v) var += (x - mean) * (x - mean);
  const double hys = 0.1 * std::sqrt(var / static_cast<double>(n));
  if (!(hys > 0.0)) return c;
  bool armed = false;  // went below -hys since the last crossing
  for (size_t i = 1; i < n; ++i) {
    const double a = v[i - 1] - mean, b = v[i] - mean;
    if (b < -hys) armed = true;
    if (armed && a < 0.0 && b >= 0.0) {
      c.t.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
      c.idx.push_back(i);
      armed = false;
    }
  }
  return c;
}

/// The slope of ln(peak-to-peak amplitude) of the cycles against time [1/s]; NaN with < 3 cycles.
double amplitude_decay_rate(const std::vector<double>& t, const std::vector<double>& v) {
  const Crossings c = upward_crossings(t, v);
  if (c.idx.size() < 4) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> tm, la;
  for (size_t j = 0; j + 1 < c.idx.size(); ++j) {
    double lo = v[c.idx[j]], hi = lo;
    for (size_t i = c.idx[j]; i < c.idx[j + 1]; ++i) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
    if (!(hi > lo)) continue;
    tm.push_back(0.5 * (c.t[j] + c.t[j + 1]));
    la.push_back(std::log(hi - lo));
  }
  if (tm.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  double mt = 0, ml = 0;
  for (size_t j = 0; j < tm.size(); ++j) mt += tm[j], ml += la[j];
  mt /= static_cast<double>(tm.size());
  ml /= static_cast<double>(tm.size());
  double sxy = 0, sxx = 0;
  for (size_t j = 0; j < tm.size(); ++j) sxy += (tm[j] - mt) * (la[j] - ml), sxx += (tm[j] - mt) * (tm[j] - mt);
  return sxy / sxx;
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string termination_name(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE: return "CONVERGENCE";
    case ceres::NO_CONVERGENCE: return "NO_CONVERGENCE";
    case ceres::FAILURE: return "FAILURE";
    case ceres::USER_SUCCESS: return "USER_SUCCESS";
    case ceres::USER_FAILURE: return "USER_FAILURE";
  }
  return "UNKNOWN";
}

}  // namespace

// ------------------------------------------------------------------------------------------------

void FitOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("FitOptions: " + what); };
  if (!std::isfinite(initial_time_shift_s)) bad("initial_time_shift_s must be finite");
  if (!(max_time_shift_s >= 0.0 && std::isfinite(max_time_shift_s))) bad("max_time_shift_s must be >= 0");
  if (fit_time_shift && std::abs(initial_time_shift_s) > max_time_shift_s)
    bad("|initial_time_shift_s| must be at most max_time_shift_s");
  if (!(loss_scale_m > 0.0)) bad("loss_scale_m must be positive");
  if (max_iterations < 1) bad("max_iterations must be at least 1");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) || !(parameter_tolerance >= 0.0))
    bad("tolerances must be >= 0");
  if (!(min_reciprocal_condition > 0.0 && min_reciprocal_condition < 1.0))
    bad("min_reciprocal_condition must be in (0, 1)");
  if (!(max_relative_std > 0.0) || !(alpha_std_floor_per_s > 0.0))
    bad("max_relative_std and alpha_std_floor_per_s must be positive");
}

const FitParameter* FitSummary::find(const std::string& name) const {
  for (const FitParameter& p : parameters)
    if (p.name == name) return &p;
  return nullptr;
}

std::string FitSummary::brief_report() const {
  std::ostringstream s;
  s.precision(6);
  s << "fit " << (converged ? "converged" : "NOT converged") << " (" << termination << "), " << iterations
    << " iterations, " << residuals << " residuals, rms " << rms_residual_m << " m\n";
  for (const FitParameter& p : parameters)
    s << "  " << p.name << ": start " << p.start << ", initial " << p.initial << ", fitted " << p.value << " +- "
      << p.std << "\n";
  s << "  correlation(E, alpha) " << correlation_e_alpha << ", reciprocal condition " << reciprocal_condition << "\n";
  s << "  simulations: " << double_simulations << " double, " << jet_simulations << " jet, " << failed_simulations
    << " failed; " << seconds_estimates << " s estimates + " << seconds_least_squares << " s least squares = "
    << seconds_total << " s";
  if (!warning.empty()) s << "\n  warning: " << warning;
  return s.str();
}

double mean_crossing_period(const std::vector<double>& t_s, const std::vector<double>& value) {
  const Crossings c = upward_crossings(t_s, value);
  if (c.t.size() < 2) return 0.0;
  return (c.t.back() - c.t.front()) / static_cast<double>(c.t.size() - 1);
}

std::vector<std::string> fit_unknown_names(const FitOptions& options) {
  std::vector<std::string> names = {"youngs_modulus_pa", "alpha_per_s"};
  if (options.fit_beta) names.push_back("beta_s");
  if (options.fit_time_shift) names.push_back("time_shift_s");
  if (options.fit_calibration) {
    names.push_back("rotation_rad");
    names.push_back("offset_x_m");
    names.push_back("offset_y_m");
  }
  if (options.fit_tip_mass) names.push_back("tip_mass_kg");
  return names;
}

void fit_residuals(const CantileverExperiment& experiment, const MeasuredPath& track, const FitOptions& options,
                   const Eigen::VectorXd& unknowns, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  options.validate();
  const Layout L = make_layout(options);
  if (unknowns.size() != L.n) throw std::invalid_argument("fit_residuals: wrong number of unknowns");
  if (options.fit_tip_mass && !experiment.beam.tip_body)
    throw std::invalid_argument("fit: fit_tip_mass needs a tip body in the experiment");
  Eigen::VectorXd unit = Eigen::VectorXd::Ones(L.n);
  unit[L.s] = experiment.beam.youngs_modulus_pa;
  if (L.beta >= 0) unit[L.beta] = kBetaUnit;
  if (L.mass >= 0) unit[L.mass] = experiment.beam.tip_body->mass_kg;
  const Eigen::VectorXd x = unknowns.cwiseQuotient(unit);
  FitOptions o = options;
  o.derivatives_on_trial_steps = J != nullptr;
  FitProblem problem(experiment, track, o, L);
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

namespace {
FitSummary fit_whole_track(const CantileverExperiment& experiment, const MeasuredPath& track,
                           const FitOptions& options);

MeasuredPath first_part(const MeasuredPath& track, double duration_s) {
  MeasuredPath p;
  for (size_t k = 0; k < track.size() && track.t_s[k] <= track.t_s[0] + duration_s; ++k) {
    p.t_s.push_back(track.t_s[k]);
    p.x_m.push_back(track.x_m[k]);
    p.y_m.push_back(track.y_m[k]);
  }
  return p;
}
}  // namespace

FitSummary fit_cantilever(const CantileverExperiment& experiment, const MeasuredPath& track,
                          const FitOptions& options) {
  options.validate();
  const double window = options.continuation_window_s;
  const double span = track.size() > 1 ? track.t_s.back() - track.t_s.front() : 0.0;
  if (!(window > 0.0) || span <= 1.5 * window) return fit_whole_track(experiment, track, options);
  const auto t_start = Clock::now();
  CantileverExperiment start = experiment;
  FitOptions stage = options;
  stage.continuation_window_s = 0.0;
  std::vector<std::string> log;
  int doubles = 0, jets = 0, failed = 0;
  for (double w = window; w < span / 1.5; w *= 2.0) {
    FitSummary s;
    try {
      s = fit_whole_track(start, first_part(track, w), stage);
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
    start.beam.youngs_modulus_pa = s.youngs_modulus_pa;
    start.beam.damping.alpha_per_s = s.alpha_per_s;
    if (const FitParameter* b = s.find("beta_s")) start.beam.damping.beta_s = b->value;
    if (const FitParameter* mt = s.find("tip_mass_kg"); mt && start.beam.tip_body) start.beam.tip_body->mass_kg = mt->value;
    stage.initial_time_shift_s = s.time_shift_s;
    stage.estimate_youngs_modulus = stage.estimate_alpha = stage.estimate_time_shift = false;
  }
  FitSummary out = fit_whole_track(start, track, stage);
  // Report the user's starting values, and the work of every stage.
  for (FitParameter& p : out.parameters) {
    if (p.name == "youngs_modulus_pa") p.start = experiment.beam.youngs_modulus_pa;
    if (p.name == "alpha_per_s") p.start = experiment.beam.damping.alpha_per_s;
    if (p.name == "beta_s") p.start = experiment.beam.damping.beta_s;
    if (p.name == "time_shift_s") p.start = options.initial_time_shift_s;
    if (p.name == "tip_mass_kg" && experiment.beam.tip_body) p.start = experiment.beam.tip_body->mass_kg;
  }
  log.insert(log.end(), out.estimate_log.begin(), out.estimate_log.end());
  out.estimate_log = log;
  out.double_simulations += doubles;
  out.jet_simulations += jets;
  out.failed_simulations += failed;
  out.seconds_total = std::chrono::duration<double>(Clock::now() - t_start).count();
  return out;
}

namespace {
FitSummary fit_whole_track(const CantileverExperiment& experiment, const MeasuredPath& track,
                           const FitOptions& options) {
  const auto t_start = Clock::now();
  options.validate();
  if (track.x_m.size() != track.size() || track.y_m.size() != track.size())
    throw std::invalid_argument("fit: the track's t_s, x_m and y_m differ in length");
  for (size_t k = 0; k < track.size(); ++k)
    if (!std::isfinite(track.t_s[k]) || !std::isfinite(track.x_m[k]) || !std::isfinite(track.y_m[k]))
      throw std::invalid_argument("fit: sample " + std::to_string(k) + " of the track is not finite");
  for (size_t k = 1; k < track.size(); ++k)
    if (!(track.t_s[k] > track.t_s[k - 1])) throw std::invalid_argument("fit: the track's times must increase");
  if (options.fit_tip_mass && !experiment.beam.tip_body)
    throw std::invalid_argument("fit: fit_tip_mass needs a tip body in the experiment");
  const Layout L = make_layout(options);
  if (2 * static_cast<int>(track.size()) <= L.n)
    throw std::invalid_argument("fit: the track has " + std::to_string(track.size()) +
                                " samples, too few for " + std::to_string(L.n) + " unknowns");
  experiment.beam.validate();

  FitProblem problem(experiment, track, options, L);
  const Parameters<double> nominal = problem.model().nominal_parameters();
  const double E_ref = experiment.beam.youngs_modulus_pa;
  const double m_ref = experiment.beam.tip_body ? experiment.beam.tip_body->mass_kg : 0.0;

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
  const bool use_y = variance(track.y_m) >= variance(track.x_m);
  const std::vector<double>& measured = use_y ? track.y_m : track.x_m;
  const double period = mean_crossing_period(track.t_s, measured);
  // The estimates run on the first 4.5 periods of the track (or all of it): shorter simulations,
  // and the least squares only needs a start inside its basin.
  MeasuredPath head;
  const double head_end = period > 0.0 ? track.t_s.front() + 4.5 * period : track.t_s.back();
  for (size_t k = 0; k < track.size() && track.t_s[k] <= head_end; ++k) {
    head.t_s.push_back(track.t_s[k]);
    head.x_m.push_back(track.x_m[k]);
    head.y_m.push_back(track.y_m[k]);
  }
  const bool use_head = head.size() >= 8 && head.size() + track.size() / 5 < track.size();
  const MeasuredPath& et = use_head ? head : track;
  const std::vector<double>& measured_et = use_y ? et.y_m : et.x_m;
  const double period_et = mean_crossing_period(et.t_s, measured_et);
  FitProblem est(experiment, et, options, L);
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
  auto simulated_signal = [&](const std::vector<double>& xs, bool use_y) {
    if (!simulates(xs)) throw FitError("fit: the simulation failed at the starting values: " + last_failure);
    std::vector<double> v(et.size());
    for (size_t k = 0; k < et.size(); ++k) v[k] = re[2 * k + (use_y ? 1 : 0)] + (use_y ? et.y_m[k] : et.x_m[k]);
    return v;
  };

  auto match_period = [&]() {
    if (!(period_et > 0.0)) {
      sum.estimate_log.push_back("E: no oscillation period in the track; E starts at the experiment's");
      return;
    }
    // Secant steps on log(period) against log(E factor), the first with the slope -1/2 of a
    // linear beam (period ~ E^-1/2); gravity and large deflection make the true slope smaller.
    double slope = -0.5, last_ls = 0.0, last_lp = 0.0;
    for (int it = 0; it < 5; ++it) {
      const double ps = mean_crossing_period(et.t_s, simulated_signal(x, use_y));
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
    MarkerPath<double> path;
    try {
      path = est.simulate<double>(x.data(), et.t_s.back() + options.max_time_shift_s + 2 * h);
    } catch (const std::exception& e) {
      throw FitError(std::string("fit: the simulation failed at the starting values: ") + e.what());
    }
    // Least-squares lag search over the first two periods (or the whole track).
    const double window_end = period > 0.0 ? et.t_s.front() + 2.0 * period : et.t_s.back();
    size_t kend = 0;
    while (kend < et.size() && et.t_s[kend] <= window_end) ++kend;
    kend = std::max<size_t>(kend, std::min<size_t>(et.size(), 8));
    PathParts parts;
    Eigen::Vector2d dpdt;
    auto ssd = [&](double lag) {
      double s = 0;
      for (size_t k = 0; k < kend; ++k) {
        sample_path(path, et.t_s[k] + lag, &parts, &dpdt);
        s += std::pow(parts(0, 0) - et.x_m[k], 2) + std::pow(parts(1, 0) - et.y_m[k], 2);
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
    const double ls = amplitude_decay_rate(et.t_s, simulated_signal(x, use_y));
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
  cp.AddResidualBlock(new SimulationCost(&problem), loss, x.data());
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
  for (size_t k = 0; k < track.size(); ++k) {
    sum.x_fit_m[k] = r[2 * k] + track.x_m[k];
    sum.y_fit_m[k] = r[2 * k + 1] + track.y_m[k];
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
  return sum;
}
}  // namespace

}  // namespace flexid::identify
