#include "flexid/identify/fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "fit_problem.h"
#include "flexid/ancf/experiment.h"

namespace flexid::identify {

namespace detail {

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

namespace {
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
}  // namespace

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

}  // namespace detail

namespace {

using detail::upward_crossings;
using detail::Crossings;

/// The beam for fit_problem.h: planar (x, y), ancf::simulate_marker, E in beam.youngs_modulus_pa.
struct BeamTraits {
  using Experiment = ancf::CantileverExperiment;
  using Model = ancf::CantileverModel;
  template <typename T>
  using Path = ancf::MarkerPath<T>;
  static constexpr int kDim = 2;
  static constexpr const char* kName = "beam";
  static const ancf::CantileverSpec& spec(const Experiment& ex) { return ex.beam; }
  template <typename T>
  static Path<T> simulate(const Model& model, const Experiment& ex, const ancf::Parameters<T>& p) {
    return ancf::simulate_marker<T>(model, ex, p);
  }
  static double youngs_modulus(const Experiment& ex) { return ex.beam.youngs_modulus_pa; }
  static void set_youngs_modulus(Experiment& ex, double e) { ex.beam.youngs_modulus_pa = e; }
  static const ancf::RayleighDamping& damping(const Experiment& ex) { return ex.beam.damping; }
  static ancf::RayleighDamping& damping(Experiment& ex) { return ex.beam.damping; }
  static bool has_tip_body(const Experiment& ex) { return ex.beam.tip_body.has_value(); }
  static double tip_mass(const Experiment& ex) { return ex.beam.tip_body->mass_kg; }
  static void set_tip_mass(Experiment& ex, double m) { ex.beam.tip_body->mass_kg = m; }
  static void validate(const Experiment& ex) { ex.beam.validate(); }
};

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

void fit_residuals(const ancf::CantileverExperiment& experiment, const MeasuredPath& track, const FitOptions& options,
                   const Eigen::VectorXd& unknowns, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  detail::fit_residuals_impl<BeamTraits>(experiment, track, options, unknowns, r, J);
}

FitSummary fit_cantilever(const ancf::CantileverExperiment& experiment, const MeasuredPath& track,
                          const FitOptions& options) {
  return detail::fit_with_continuation<BeamTraits>(experiment, track, options);
}

}  // namespace flexid::identify
