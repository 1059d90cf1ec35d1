#include "fit_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fit_model_impl.h"

namespace flexid::identify::detail {

bool& in_parallel_work() {
  thread_local bool flag = false;
  return flag;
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

FitModel::FitModel(const MeasuredPath& track, const FitOptions& options, const Layout& layout,
                   const Observation& observation, const ancf::Parameters<double>& nominal, double step_s)
    : track_(track), opt_(options), L_(layout), obs_(observation), d_(observation.dimensions()), nominal_(nominal),
      step_s_(step_s) {}

double FitModel::time_shift(const double* x) const {
  return L_.has(FitUnknown::kTimeShift) ? x[L_.at(FitUnknown::kTimeShift)] : opt_.initial_time_shift_s;
}

double FitModel::default_duration(const double* x) const {
  return std::max(track_.t_s.back() + std::max(time_shift(x), 0.0), 0.0) + 2 * step_s_;
}

namespace {
// The calibration correction q = R p + c: R turns about world z by the rotation unknown.
struct Correction {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity(), dR = Eigen::Matrix3d::Zero();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
};
Correction correction(const Layout& L, const double* x) {
  Correction k;
  if (L.has(FitUnknown::kRotation)) {
    const double th = x[L.at(FitUnknown::kRotation)], cs = std::cos(th), sn = std::sin(th);
    k.R.topLeftCorner<2, 2>() << cs, -sn, sn, cs;
    k.dR.topLeftCorner<2, 2>() << -sn, -cs, cs, -sn;
  }
  if (L.has(FitUnknown::kOffsetX)) k.c.x() = x[L.at(FitUnknown::kOffsetX)];
  if (L.has(FitUnknown::kOffsetY)) k.c.y() = x[L.at(FitUnknown::kOffsetY)];
  return k;
}
}  // namespace

Eigen::Vector3d FitModel::predict(const PathSample& s, const double* x) const {
  const Correction k = correction(L_, x);
  return obs_.predict(k.R * s.parts.col(0) + k.c, nullptr);
}

void FitModel::residuals(const PathSampler& path, const double* x, double* r, double* J) const {
  const int n = L_.n, d = d_;
  const double t0 = time_shift(x), w = obs_.metres_per_unit();
  const Correction k = correction(L_, x);
  Eigen::Matrix3d Jo;
  for (size_t f = 0; f < track_.size(); ++f) {
    const PathSample s = path.at(track_.t_s[f] + t0);
    const Eigen::Vector3d p = s.parts.col(0);
    const Eigen::Vector3d m = obs_.predict(k.R * p + k.c, J ? &Jo : nullptr);
    const Eigen::Vector3d measured = obs_.measured(track_, f);
    for (int i = 0; i < d; ++i) r[d * f + i] = w * (m[i] - measured[i]);
    if (!J) continue;
    const Eigen::Matrix3d A = w * Jo;  // d r / d q
    double* rows = J + static_cast<size_t>(d) * f * n;
    std::fill(rows, rows + d * n, 0.0);
    auto set_column = [&](int column, const Eigen::Vector3d& dq) {
      const Eigen::Vector3d dr = A * dq;
      for (int i = 0; i < d; ++i) rows[i * n + column] = dr[i];
    };
    for (int slot = 0; slot < L_.slots(); ++slot) set_column(L_.column_of_slot[slot], k.R * s.parts.col(1 + slot));
    if (L_.has(FitUnknown::kTimeShift)) set_column(L_.at(FitUnknown::kTimeShift), k.R * s.velocity_m_s);
    if (L_.has(FitUnknown::kRotation)) set_column(L_.at(FitUnknown::kRotation), k.dR * p);
    if (L_.has(FitUnknown::kOffsetX)) set_column(L_.at(FitUnknown::kOffsetX), Eigen::Vector3d::UnitX());
    if (L_.has(FitUnknown::kOffsetY)) set_column(L_.at(FitUnknown::kOffsetY), Eigen::Vector3d::UnitY());
  }
}

void FitModel::evaluate(const double* x, double* r, double* J, bool values_only) {
  const int m = num_residuals(), n = L_.n;
  const bool same = !cache_x_.empty() && std::equal(x, x + n, cache_x_.begin());
  if (!(same && (cache_has_J_ || !J))) {
    const bool jet = J || (opt_.derivatives_on_trial_steps && !values_only);
    cache_x_.assign(x, x + n);
    cache_has_J_ = false;
    cache_r_.resize(m);
    cache_path_.reset();
    cache_path_ = simulate(x, jet, default_duration(x));
    (jet ? jet_simulations : double_simulations)++;
    if (jet) cache_J_.resize(static_cast<size_t>(m) * n);
    residuals(*cache_path_, x, cache_r_.data(), jet ? cache_J_.data() : nullptr);
    cache_has_J_ = jet;
  }
  std::copy(cache_r_.begin(), cache_r_.end(), r);
  if (J) std::copy(cache_J_.begin(), cache_J_.end(), J);
}

bool FitModel::try_evaluate(const double* x, double* r, double* J) {
  try {
    evaluate(x, r, J);
    return true;
  } catch (const std::exception& e) {
    cache_x_.clear();
    cache_path_.reset();
    ++failed_simulations;
    if (first_failure.empty()) first_failure = e.what();
    return false;
  }
}

std::unique_ptr<PathSampler> FitModel::simulate_double(const double* x, double duration_s) {
  ++double_simulations;
  return simulate(x, false, duration_s);
}

void FitModel::fitted(const double* x, std::vector<Eigen::Vector3d>* world, std::vector<Eigen::Vector3d>* predicted) {
  // The simulation of the last evaluation when it was at x (the solution's), else a new one.
  const bool cached = cache_path_ && !cache_x_.empty() && std::equal(x, x + L_.n, cache_x_.begin());
  std::unique_ptr<PathSampler> fresh;
  if (!cached) fresh = simulate_double(x, default_duration(x));
  const PathSampler* path = cached ? cache_path_.get() : fresh.get();
  const Correction k = correction(L_, x);
  const double t0 = time_shift(x);
  world->resize(track_.size());
  predicted->resize(track_.size());
  for (size_t f = 0; f < track_.size(); ++f) {
    (*world)[f] = k.R * path->at(track_.t_s[f] + t0).parts.col(0) + k.c;
    (*predicted)[f] = obs_.predict((*world)[f], nullptr);
  }
}

std::vector<double> FitModel::residual_rates(const double* x) {
  const bool cached = cache_path_ && !cache_x_.empty() && std::equal(x, x + L_.n, cache_x_.begin());
  std::unique_ptr<PathSampler> fresh;
  if (!cached) fresh = simulate_double(x, default_duration(x));
  const PathSampler* path = cached ? cache_path_.get() : fresh.get();
  const Correction k = correction(L_, x);
  const double t0 = time_shift(x), w = obs_.metres_per_unit();
  std::vector<double> out(static_cast<size_t>(num_residuals()));
  Eigen::Matrix3d Jo;
  for (size_t f = 0; f < track_.size(); ++f) {
    const PathSample s = path->at(track_.t_s[f] + t0);
    obs_.predict(k.R * s.parts.col(0) + k.c, &Jo);
    const Eigen::Vector3d rate = w * Jo * (k.R * s.velocity_m_s);
    for (int i = 0; i < d_; ++i) out[static_cast<size_t>(d_) * f + i] = rate[i];
  }
  return out;
}

}  // namespace flexid::identify::detail
