// The fit (fit.h): its stages (fit_stages.h) one after the other, and the continuation in time.
#include "flexid/identify/fit.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "fit_stages.h"

namespace flexid::identify {

namespace detail {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <class Model>
bool has_tip_body(const ancf::Experiment<Model>& ex) {
  return ex.structure.tip_body.has_value();
}
template <class Model>
double tip_mass(const ancf::Experiment<Model>& ex) {
  return has_tip_body(ex) ? ex.structure.tip_body->mass_kg : 0.0;
}

// The observation given, or the world coordinates the track has.
std::unique_ptr<Observation> default_observation(const MeasuredPath& track) {
  return world_observation(track.z_m.empty() ? 2 : 3);
}

// The starting point of the least squares in internal units: E and tip mass factors 1, the
// experiment's damping, the options' t0, no calibration correction.
template <class Model>
std::vector<double> starting_point(const ancf::Experiment<Model>& ex, const FitOptions& o, const Layout& L) {
  std::vector<double> x(static_cast<size_t>(L.n), 0.0);
  x[L.at(FitUnknown::kYoungsModulus)] = 1.0;
  x[L.at(FitUnknown::kAlpha)] = std::max(ex.structure.damping.alpha_per_s, 0.0);
  if (L.has(FitUnknown::kBeta)) x[L.at(FitUnknown::kBeta)] = std::max(ex.structure.damping.beta_s, 0.0) / 1.0e-3;
  if (L.has(FitUnknown::kTimeShift)) x[L.at(FitUnknown::kTimeShift)] = o.initial_time_shift_s;
  if (L.has(FitUnknown::kTipMass)) x[L.at(FitUnknown::kTipMass)] = 1.0;
  return x;
}

/// One fit of the whole track: the four stages.
template <class Model>
FitSummary fit_whole_track(const ancf::Experiment<Model>& ex, const MeasuredPath& track, const FitOptions& o,
                           const Observation& obs) {
  const auto t_start = Clock::now();
  const Layout L = make_layout(o);
  check_fit_inputs(track, o, obs, L, Model::kDim, has_tip_body(ex), Model::kName);
  ex.structure.validate();
  FitSummary sum;
  sum.model = Model::kName;
  std::vector<double> x = starting_point(ex, o, L);
  const std::vector<double> x_start = x;
  const EstimationWindow window = estimation_window(track, obs);
  const MeasuredPath head = samples_until(track, window.head_end_s);
  const std::unique_ptr<FitModel> estimates = make_fit_model(ex, head, o, L, obs);
  estimate_starting_values(*estimates, o, window, ex.simulation.integrator.step_s, &x, &sum.estimate_log,
                           &sum.warnings);
  const std::vector<double> x_initial = x;
  sum.seconds_estimates = seconds_since(t_start);

  const auto t_ls = Clock::now();
  const std::unique_ptr<FitModel> model = make_fit_model(ex, track, o, L, obs);
  LeastSquares solver(*model, o, &x);
  solver.solve();
  const Eigen::VectorXd unit = internal_units(L, ex.structure.reference_youngs_modulus_pa(), tip_mass(ex));
  summarise_solution(*model, solver, o, x, x_start, x_initial, unit, &sum);
  add_uncertainty_budget(ex, o, *model, x, unit, &sum);
  if (model->failed_simulations > 0)
    sum.estimate_log.push_back(std::to_string(model->failed_simulations) +
                               " trial steps were rejected because the simulation failed: " + model->first_failure);
  sum.double_simulations = model->double_simulations + estimates->double_simulations;
  sum.jet_simulations = model->jet_simulations + estimates->jet_simulations;
  sum.failed_simulations = model->failed_simulations;
  sum.seconds_least_squares = seconds_since(t_ls);
  sum.seconds_total = seconds_since(t_start);
  return sum;
}

// The experiment a continuation stage starts the next from: the fitted values in place of the start.
template <class Model>
void take_fitted_values(const FitSummary& s, ancf::Experiment<Model>* ex, FitOptions* stage) {
  ex->structure.set_youngs_modulus_pa(s.youngs_modulus_pa);
  ex->structure.damping.alpha_per_s = s.alpha_per_s;
  if (const FitParameter* b = s.find("beta_s")) ex->structure.damping.beta_s = b->value;
  if (const FitParameter* m = s.find("tip_mass_kg"); m && has_tip_body(*ex)) ex->structure.tip_body->mass_kg = m->value;
  stage->initial_time_shift_s = s.time_shift_s;
  stage->estimate_youngs_modulus = stage->estimate_alpha = stage->estimate_time_shift = false;
}

// The last stage reports the user's starting values and the work of every stage.
template <class Model>
void report_whole_continuation(const ancf::Experiment<Model>& ex, const FitOptions& o, std::vector<std::string> log,
                               int doubles, int jets, int failed, FitSummary* out) {
  for (FitParameter& p : out->parameters) {
    if (p.name == "youngs_modulus_pa") p.start = ex.structure.reference_youngs_modulus_pa();
    if (p.name == "alpha_per_s") p.start = ex.structure.damping.alpha_per_s;
    if (p.name == "beta_s") p.start = ex.structure.damping.beta_s;
    if (p.name == "time_shift_s") p.start = o.initial_time_shift_s;
    if (p.name == "tip_mass_kg" && has_tip_body(ex)) p.start = tip_mass(ex);
  }
  log.insert(log.end(), out->estimate_log.begin(), out->estimate_log.end());
  out->estimate_log = log;
  out->double_simulations += doubles;
  out->jet_simulations += jets;
  out->failed_simulations += failed;
}

/// The fit with continuation in time (FitOptions::continuation_window_s).
template <class Model>
FitSummary fit_with_continuation(const ancf::Experiment<Model>& ex, const MeasuredPath& track, const FitOptions& o,
                                 const Observation& obs) {
  o.validate();
  const std::vector<double> windows = continuation_windows(track, o.continuation_window_s);
  if (windows.empty()) return fit_whole_track(ex, track, o, obs);
  const auto t_start = Clock::now();
  ancf::Experiment<Model> start = ex;
  FitOptions stage = o;
  stage.continuation_window_s = 0.0;
  stage.uncertainty.enabled = false;  // the budget of the last stage only
  std::vector<std::string> log;
  std::vector<Warning> fallbacks;  // the first stage's starting estimates' caveats
  int doubles = 0, jets = 0, failed = 0;
  for (double w : windows) {
    FitSummary s;
    try {
      s = fit_whole_track(start, samples_until(track, track.t_s[0] + w), stage, obs);
    } catch (const std::exception& e) {
      log.push_back("continuation: the first " + std::to_string(w) + " s could not be fitted (" + e.what() +
                    "); going on from the last start");
      continue;
    }
    for (const Warning& w : s.warnings)
      if (w.code == "estimate_fallback") fallbacks.push_back(w);
    doubles += s.double_simulations;
    jets += s.jet_simulations;
    failed += s.failed_simulations;
    log.insert(log.end(), s.estimate_log.begin(), s.estimate_log.end());
    std::ostringstream m;
    m << "continuation: first " << w << " s of the track: E " << s.youngs_modulus_pa << " Pa, alpha " << s.alpha_per_s
      << " 1/s, t0 " << s.time_shift_s << " s";
    log.push_back(m.str());
    take_fitted_values(s, &start, &stage);
  }
  stage.uncertainty = o.uncertainty;
  stage.continuation_window_s = o.continuation_window_s;  // the budget's refits follow the same windows
  FitSummary out = fit_whole_track(start, track, stage, obs);
  report_whole_continuation(ex, o, std::move(log), doubles, jets, failed, &out);
  out.warnings.insert(out.warnings.begin(), fallbacks.begin(), fallbacks.end());
  out.seconds_total = seconds_since(t_start);
  return out;
}

}  // namespace
}  // namespace detail

template <class Model>
FitSummary fit(const ancf::Experiment<Model>& experiment, const MeasuredPath& track, const FitOptions& options,
               const Observation* observation) {
  const std::unique_ptr<Observation> own = observation ? nullptr : detail::default_observation(track);
  const Observation& obs = observation ? *observation : *own;
  FitSummary s = detail::fit_with_continuation(experiment, track, options, obs);
  detail::add_damping_caveat(track, obs, &s);
  return s;
}

FitSummary fit(const ancf::AnyExperiment& experiment, const MeasuredPath& track, const FitOptions& options,
               const Observation* observation) {
  return std::visit([&](const auto& ex) { return fit(ex, track, options, observation); }, experiment);
}

template <class Model>
void fit_residuals(const ancf::Experiment<Model>& ex, const MeasuredPath& track, const FitOptions& options,
                   const Eigen::VectorXd& unknowns, Eigen::VectorXd* r, Eigen::MatrixXd* J,
                   const Observation* observation) {
  const std::unique_ptr<Observation> own = observation ? nullptr : detail::default_observation(track);
  const Observation& obs = observation ? *observation : *own;
  const detail::Layout L = detail::make_layout(options);
  if (unknowns.size() != L.n) throw std::invalid_argument("fit_residuals: wrong number of unknowns");
  detail::check_fit_inputs(track, options, obs, L, Model::kDim, detail::has_tip_body(ex), Model::kName);
  const Eigen::VectorXd unit =
      detail::internal_units(L, ex.structure.reference_youngs_modulus_pa(), detail::tip_mass(ex));
  const Eigen::VectorXd x = unknowns.cwiseQuotient(unit);
  FitOptions o = options;
  o.derivatives_on_trial_steps = J != nullptr;
  const std::unique_ptr<detail::FitModel> model = detail::make_fit_model(ex, track, o, L, obs);
  const int m = model->num_residuals();
  r->resize(m);
  if (J) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Jr(m, L.n);
    model->evaluate(x.data(), r->data(), Jr.data());
    *J = Jr * unit.cwiseInverse().asDiagonal();
  } else {
    model->evaluate(x.data(), r->data(), nullptr, true);
  }
}

#define FLEXID_INSTANTIATE(Model)                                                                               \
  template FitSummary fit<Model>(const ancf::Experiment<Model>&, const MeasuredPath&, const FitOptions&,        \
                                 const Observation*);                                                           \
  template void fit_residuals<Model>(const ancf::Experiment<Model>&, const MeasuredPath&, const FitOptions&,    \
                                     const Eigen::VectorXd&, Eigen::VectorXd*, Eigen::MatrixXd*, const Observation*);
FLEXID_INSTANTIATE(ancf::CantileverModel)
FLEXID_INSTANTIATE(ancf::PlateModel)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::identify
