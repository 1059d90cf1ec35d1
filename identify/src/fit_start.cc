// Stage 2 of the fit: the starting values, by the named estimators of fit_estimates.h.
#include <cmath>
#include <sstream>

#include "fit_stages.h"
#include "flexid/identify/fit.h"
#include "flexid/identify/fit_estimates.h"

namespace flexid::identify::detail {

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

namespace {

// The predicted coordinate c at the frame times (the residuals plus the measurement).
std::vector<double> simulated_signal(FitModel& m, const std::vector<double>& x, int c) {
  std::vector<double> r(static_cast<size_t>(m.num_residuals()));
  m.evaluate(x.data(), r.data(), nullptr, true);
  const int d = m.dimensions();
  const double w = m.observation().metres_per_unit();
  std::vector<double> v(m.track().size());
  for (size_t k = 0; k < v.size(); ++k) v[k] = r[d * k + c] / w + m.observation().measured(m.track(), k)[c];
  return v;
}

bool simulates(FitModel& m, const std::vector<double>& x, std::string* why) {
  try {
    simulated_signal(m, x, 0);
    return true;
  } catch (const std::exception& e) {
    *why = e.what();
    return false;
  }
}

// A start that cannot be simulated (a soft, undamped beam released straight can whip round beyond
// what the simulator follows) is made stiffer when E is to be estimated; the period match then
// comes back down.
void ensure_simulates(FitModel& m, const FitOptions& o, std::vector<double>* x, std::vector<std::string>* log) {
  const int s = m.layout().at(FitUnknown::kYoungsModulus);
  std::string why;
  if (simulates(m, *x, &why)) return;
  bool ok = false;
  std::string ignored;
  for (int k = 1; k <= 4 && !ok && o.estimate_youngs_modulus; ++k) {
    (*x)[s] = std::pow(1.25, k);
    ok = simulates(m, *x, &ignored);
  }
  if (!ok) throw FitError("fit: the simulation failed at the starting values: " + why);
  log->push_back("E: the simulation failed at the experiment's E (" + why + "); starting from E factor " +
                 format_number((*x)[s]));
}

void match_period(FitModel& m, int c, std::vector<double>* x, std::vector<std::string>* log,
                  std::vector<Warning>* warnings) {
  const int s = m.layout().at(FitUnknown::kYoungsModulus);
  std::vector<double> measured(m.track().size());
  for (size_t k = 0; k < measured.size(); ++k) measured[k] = m.observation().measured(m.track(), k)[c];
  auto simulated = [&](double factor) {
    std::vector<double> xs = *x;
    xs[s] = factor;
    return simulated_signal(m, xs, c);
  };
  std::string fallback;
  (*x)[s] = estimate_stiffness_factor(simulated, m.track().t_s, measured, (*x)[s], log, &fallback);
  if (!fallback.empty())
    warnings->push_back({"estimate_fallback", Severity::kWarning,
                         "the period estimate of E could not work (" + fallback +
                             "); E started from a coarse scan of the simulated period",
                         "youngs_modulus_pa"});
}

void search_time_shift(FitModel& m, const FitOptions& o, const EstimationWindow& w, double h, std::vector<double>* x,
                       std::vector<std::string>* log) {
  std::unique_ptr<PathSampler> path;
  try {
    path = m.simulate_double(x->data(), m.track().t_s.back() + o.max_time_shift_s + 2 * h);
  } catch (const std::exception& e) {
    throw FitError(std::string("fit: the simulation failed at the starting values: ") + e.what());
  }
  std::vector<Eigen::Vector3d> measured(m.track().size());
  for (size_t k = 0; k < measured.size(); ++k) measured[k] = m.observation().measured(m.track(), k);
  // The least-squares lag over the first two periods (or the whole track).
  const double window_end = w.period_s > 0.0 ? m.track().t_s.front() + 2.0 * w.period_s : m.track().t_s.back();
  const auto predicted = [&](double t) { return m.predict(path->at(t), x->data()); };
  const int t0 = m.layout().at(FitUnknown::kTimeShift);
  (*x)[t0] = estimate_time_shift(predicted, m.track().t_s, measured, m.dimensions(), o.max_time_shift_s, h, window_end);
  log->push_back("time shift: lag search over +-" + format_number(o.max_time_shift_s) + " s -> " +
                 format_number((*x)[t0]) + " s");
}

void match_decay(FitModel& m, int c, std::vector<double>* x, std::vector<std::string>* log) {
  const int a = m.layout().at(FitUnknown::kAlpha);
  std::vector<double> measured(m.track().size());
  for (size_t k = 0; k < measured.size(); ++k) measured[k] = m.observation().measured(m.track(), k)[c];
  std::vector<double> simulated;
  try {
    simulated = simulated_signal(m, *x, c);
  } catch (const std::exception& e) {
    throw FitError(std::string("fit: the simulation failed at the starting values: ") + e.what());
  }
  const double alpha = estimate_alpha(m.track().t_s, measured, simulated, (*x)[a]);
  if (std::isfinite(alpha)) {
    log->push_back("alpha: amplitude decay " + format_number(-amplitude_decay_rate(m.track().t_s, measured)) +
                   " 1/s measured vs " + format_number(-amplitude_decay_rate(m.track().t_s, simulated)) +
                   " 1/s simulated -> alpha " + format_number(alpha));
    (*x)[a] = alpha;
  } else {
    log->push_back("alpha: fewer than 3 cycles; alpha starts at the experiment's");
  }
}

}  // namespace

void estimate_starting_values(FitModel& m, const FitOptions& o, const EstimationWindow& w, double h,
                              std::vector<double>* x, std::vector<std::string>* log, std::vector<Warning>* warnings) {
  if (!w.note.empty()) log->push_back(w.note);
  if (w.on_head)
    log->push_back("estimates on the first " + format_number(m.track().t_s.back() - m.track().t_s.front()) +
                   " s of the track");
  ensure_simulates(m, o, x, log);
  if (o.estimate_youngs_modulus) match_period(m, w.coordinate, x, log, warnings);
  const Layout& L = m.layout();
  if (L.has(FitUnknown::kTimeShift) && o.estimate_time_shift && o.max_time_shift_s > 0.0) {
    const double before = (*x)[L.at(FitUnknown::kTimeShift)];
    search_time_shift(m, o, w, h, x, log);
    if (o.estimate_youngs_modulus && std::abs((*x)[L.at(FitUnknown::kTimeShift)] - before) > h)
      match_period(m, w.coordinate, x, log, warnings);
  }
  if (o.estimate_alpha) match_decay(m, w.coordinate, x, log);
}

}  // namespace flexid::identify::detail
