#include "flexid/identify/fit_estimates.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace flexid::identify {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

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

// The least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t j = 0; j < x.size(); ++j) mx += x[j], my += y[j];
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxy = 0, sxx = 0;
  for (size_t j = 0; j < x.size(); ++j) sxy += (x[j] - mx) * (y[j] - my), sxx += (x[j] - mx) * (x[j] - mx);
  return sxy / sxx;
}

}  // namespace

double mean_crossing_period(const std::vector<double>& t_s, const std::vector<double>& value) {
  const Crossings c = upward_crossings(t_s, value);
  if (c.t.size() < 2) return 0.0;
  return (c.t.back() - c.t.front()) / static_cast<double>(c.t.size() - 1);
}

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
  return slope(tm, la);
}

namespace {

double standard_deviation(const std::vector<double>& v) {
  double m = 0.0, q = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) q += (x - m) * (x - m);
  return std::sqrt(q / static_cast<double>(v.size()));
}

// The simulated signal's mean-crossing period (and its standard deviation) at stiffness factor s;
// false when the simulation fails.
struct PeriodProbe {
  const std::function<std::vector<double>(double)>& simulated;
  const std::vector<double>& t;
  std::string last_failure;
  bool operator()(double s, double* p, double* std_dev = nullptr) {
    try {
      const std::vector<double> v = simulated(s);
      *p = mean_crossing_period(t, v);
      if (std_dev) *std_dev = standard_deviation(v);
      return true;
    } catch (const std::exception& e) {
      last_failure = e.what();
      return false;
    }
  }
};

// Secant steps on ln(period) against ln(s) from s; returns the last s and its simulated period.
double secant_on_period(PeriodProbe& period_at, double period, double s, double* sim_period,
                        std::vector<std::string>* log) {
  double slope_now = -0.5, last_ls = 0.0, last_lp = 0.0;
  *sim_period = 0.0;
  if (!period_at(s, sim_period)) return s;
  for (int it = 0; it < 5; ++it) {
    if (!(*sim_period > 0.0)) break;
    const double ls = std::log(s), lp = std::log(*sim_period);
    if (it > 0 && std::abs(ls - last_ls) > 1e-9) {
      const double sl = (lp - last_lp) / (ls - last_ls);
      if (sl < -0.02 && sl > -2.0) slope_now = sl;
    }
    last_ls = ls;
    last_lp = lp;
    log->push_back("E: period " + number(*sim_period) + " s simulated at E factor " + number(s) + " vs " +
                   number(period) + " s measured");
    if (std::abs(lp - std::log(period)) < 1.0e-4) break;
    // A step into parameters the simulator cannot run (a soft beam whipping round) is halved.
    double step = std::clamp((std::log(period) - lp) / slope_now, -0.7, 0.7);
    double next = 0.0;
    bool ok = period_at(s * std::exp(step), &next);
    for (int half = 0; half < 4 && !ok; ++half) {
      step *= 0.5;
      ok = period_at(s * std::exp(step), &next);
    }
    if (!ok) {
      log->push_back("E: the simulation fails beyond E factor " + number(s) + ": " + period_at.last_failure);
      break;
    }
    s *= std::exp(step);
    *sim_period = next;
  }
  return s;
}

// The factor of the grid s_start 4^k (k = -4..4) whose simulated signal is nearest the measured one
// in period and in size (|ln T_sim / T| + |ln std_sim / std|: a structure far too soft for the
// experiment sags and swings with some period too, but not with the measured amplitude); 0 when no
// grid point simulates with a period.
double scan_stiffness_factor(PeriodProbe& period_at, double period, double std_dev, double s_start,
                             std::vector<std::string>* log) {
  double best = 0.0, best_miss = std::numeric_limits<double>::infinity();
  for (int k = -4; k <= 4; ++k) {
    const double s = s_start * std::pow(4.0, k);
    double p = 0.0, sd = 0.0;
    if (!period_at(s, &p, &sd) || !(p > 0.0) || !(sd > 0.0)) continue;
    const double miss = std::abs(std::log(p / period)) + std::abs(std::log(sd / std_dev));
    if (miss < best_miss) best_miss = miss, best = s;
  }
  log->push_back(best > 0.0 ? "E: coarse scan of E factors " + number(s_start / 256) + " to " +
                                  number(s_start * 256) + ": nearest in period and amplitude at " + number(best)
                            : "E: coarse scan: no E factor from " + number(s_start / 256) + " to " +
                                  number(s_start * 256) + " gives a simulated period");
  return best;
}

}  // namespace

double estimate_stiffness_factor(const std::function<std::vector<double>(double)>& simulated,
                                 const std::vector<double>& t, const std::vector<double>& measured, double s_start,
                                 std::vector<std::string>* log, std::string* fallback) {
  const double period = mean_crossing_period(t, measured);
  if (!(period > 0.0)) {
    log->push_back("E: no oscillation period in the track; E starts at the experiment's");
    return s_start;
  }
  PeriodProbe period_at{simulated, t, ""};
  double sim_period = 0.0;
  const double s = secant_on_period(period_at, period, s_start, &sim_period, log);
  // Within 2 % of the period, the least squares takes it from here.
  if (sim_period > 0.0 && std::abs(std::log(sim_period / period)) < 0.02) return s;
  const std::string why = sim_period > 0.0
                              ? "the period match ended " + number(100 * (sim_period / period - 1)) + " % off"
                              : "the simulation at E factor " + number(s) + " has no period in the window";
  log->push_back("E: " + why + " (few cycles, aliasing or a start far off): a coarse scan instead");
  const double scanned = scan_stiffness_factor(period_at, period, standard_deviation(measured), s_start, log);
  if (fallback) *fallback = why;
  if (!(scanned > 0.0)) return sim_period > 0.0 ? s : s_start;
  const double refined = secant_on_period(period_at, period, scanned, &sim_period, log);
  return sim_period > 0.0 ? refined : scanned;
}

double estimate_time_shift(const std::function<Eigen::Vector3d(double)>& predicted, const std::vector<double>& t,
                           const std::vector<Eigen::Vector3d>& measured, int dims, double max_lag, double h,
                           double window_end) {
  size_t kend = 0;
  while (kend < t.size() && t[kend] <= window_end) ++kend;
  kend = std::max<size_t>(kend, std::min<size_t>(t.size(), 8));
  auto ssd = [&](double lag) {
    double s = 0;
    for (size_t k = 0; k < kend; ++k) {
      const Eigen::Vector3d e = predicted(t[k] + lag) - measured[k];
      for (int c = 0; c < dims; ++c) s += e[c] * e[c];
    }
    return s;
  };
  const int steps = static_cast<int>(std::ceil(max_lag / h));
  int best = 0;
  double best_v = std::numeric_limits<double>::infinity();
  std::vector<double> vals(2 * steps + 1);
  for (int j = -steps; j <= steps; ++j) {
    vals[j + steps] = ssd(std::clamp(j * h, -max_lag, max_lag));
    if (vals[j + steps] < best_v) best_v = vals[j + steps], best = j;
  }
  double lag = best * h;
  if (best > -steps && best < steps) {
    const double a = vals[best + steps - 1], b = vals[best + steps], c = vals[best + steps + 1];
    const double den = a - 2 * b + c;
    if (den > 0) lag += 0.5 * h * (a - c) / den;
  }
  return std::clamp(lag, -max_lag, max_lag);
}

double estimate_alpha(const std::vector<double>& t, const std::vector<double>& measured,
                      const std::vector<double>& simulated, double alpha_now) {
  const double lm = amplitude_decay_rate(t, measured), ls = amplitude_decay_rate(t, simulated);
  if (!std::isfinite(lm) || !std::isfinite(ls)) return std::numeric_limits<double>::quiet_NaN();
  return std::max(0.0, alpha_now + 2.0 * (ls - lm));
}

}  // namespace flexid::identify
