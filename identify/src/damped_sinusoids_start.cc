#include "damped_sinusoids_start.h"

#include <complex>
#include <utility>

#include <Eigen/Dense>

namespace flexid::identify::sinusoid_detail {

namespace {
using cd = std::complex<double>;
}  // namespace

LinearFit linear_amplitudes(const Blocks& b, size_t lo, size_t hi, const std::vector<double>& om,
                            const std::vector<double>& sg) {
  // Normal equations accumulated row by row (P <= 2 + 2K columns; no n x P matrix), each mode's
  // e^{s tau} by rotation from block to block.
  const int K = static_cast<int>(om.size()), Q = 2 + 2 * K;
  const size_t nm = static_cast<size_t>(b.M) + 1;
  std::vector<cd> sk(static_cast<size_t>(K)), stepm(static_cast<size_t>(K) * nm), z(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) {
    sk[static_cast<size_t>(k)] = cd(-sg[static_cast<size_t>(k)], om[static_cast<size_t>(k)]);
    for (size_t m = 1; m < nm; ++m)
      stepm[static_cast<size_t>(k) * nm + m] = std::exp(sk[static_cast<size_t>(k)] * (static_cast<double>(m) * b.step));
  }
  Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(Q, Q);
  Eigen::VectorXd Aty = Eigen::VectorXd::Zero(Q), row(Q);
  double yty = 0;
  LinearFit f;
  for (size_t i = lo; i < hi; ++i) {
    const double w = b.sqrtm[i];
    row[0] = w;
    row[1] = w * b.tau[i];
    for (int k = 0; k < K; ++k) {
      const size_t ku = static_cast<size_t>(k);
      z[ku] = (b.cont[i] && i > lo) ? z[ku] * stepm[ku * nm + static_cast<size_t>(b.m[i])] : std::exp(sk[ku] * b.tau[i]);
      row[2 + 2 * k] = w * z[ku].real();
      row[3 + 2 * k] = w * z[ku].imag();
    }
    const double y = w * b.mean[i];
    for (int c = 0; c < Q; ++c) {
      const double rc = row[c];
      for (int r = c; r < Q; ++r) AtA(r, c) += row[r] * rc;
      Aty[c] += y * rc;
    }
    yty += y * y;
    f.samples += b.m[i];
  }
  AtA = AtA.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd d = AtA.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd S = d.asDiagonal() * AtA * d.asDiagonal();
  f.x = d.asDiagonal() * S.ldlt().solve(d.asDiagonal() * Aty);
  f.rss = std::max(0.0, yty - 2 * f.x.dot(Aty) + f.x.dot(AtA * f.x));
  return f;
}

DecayWindows decay_windows(const Blocks& b0, const std::vector<double>& om, int P) {
  const int K = static_cast<int>(om.size());
  // A mode seen in fewer than 3 windows (it decays within the first) is looked at again in 8
  // windows over the first window's span, down to 3 levels.
  std::vector<std::vector<double>> wt(static_cast<size_t>(K)), wl(static_cast<size_t>(K)), ww(static_cast<size_t>(K));
  std::vector<char> need(static_cast<size_t>(K), 1);
  size_t span = b0.tau.size();
  // The noise: the smallest per-window residual variance (windows where the modes decay fast
  // carry model error too).
  double min_var = 1e300;
  const std::vector<double> zero(static_cast<size_t>(K), 0.0);
  for (int level = 0; level < 3; ++level) {
    const int W = std::clamp(static_cast<int>(span / static_cast<size_t>(4 * P)), 1, 8);
    if (W < 2) break;
    std::vector<std::vector<double>> lt(static_cast<size_t>(K)), ll(static_cast<size_t>(K)), lw(static_cast<size_t>(K));
    for (int w = 0; w < W; ++w) {
      const size_t lo = span * static_cast<size_t>(w) / static_cast<size_t>(W), hi = span * static_cast<size_t>(w + 1) / static_cast<size_t>(W);
      const LinearFit lf = linear_amplitudes(b0, lo, hi, om, zero);
      double tc = 0;
      for (size_t i = lo; i < hi; ++i) tc += b0.tau[i];
      tc /= static_cast<double>(hi - lo);
      const double var = lf.rss / std::max(1.0, static_cast<double>(hi - lo) - P);  // per-sample noise^2
      if (level == 0) min_var = std::min(min_var, var);
      const double se = std::sqrt(2.0 * var / lf.samples);
      for (int k = 0; k < K; ++k) {
        const double A = std::hypot(lf.x[2 + 2 * k], lf.x[3 + 2 * k]);
        if (A > 3 * se) {
          lt[static_cast<size_t>(k)].push_back(tc);
          ll[static_cast<size_t>(k)].push_back(std::log(A));
          lw[static_cast<size_t>(k)].push_back(A * A);
        }
      }
    }
    bool again = false;
    for (size_t k = 0; k < static_cast<size_t>(K); ++k) {
      if (!need[k]) continue;
      if (lt[k].size() >= wt[k].size()) {
        wt[k] = lt[k];
        wl[k] = ll[k];
        ww[k] = lw[k];
      }
      if (wt[k].size() >= 3) need[k] = 0;
      again = again || need[k];
    }
    if (!again) break;
    span /= static_cast<size_t>(W);
  }
  return {std::move(wt), std::move(wl), std::move(ww), min_var};
}

DecayStart decay_rates(const std::vector<DampedSinusoidStart>& start, const std::vector<double>& om,
                       const DecayWindows& w) {
  const int K = static_cast<int>(start.size());
  const std::vector<std::vector<double>> &wt = w.t, &wl = w.log_a, &ww = w.weight;
  std::vector<double> sg(static_cast<size_t>(K), 0.0);
  std::vector<double> a0(static_cast<size_t>(K), 0.0);  // amplitude at the first sample
  for (int k = 0; k < K; ++k) {
    const size_t ku = static_cast<size_t>(k);
    double sgk = start[ku].sigma_per_s;
    if (sgk < 0) {
      sgk = 0;
      if (wt[ku].size() >= 2) {
        double Wsum = 0, X = 0, Y = 0, Sxx = 0, Sxy = 0;
        for (size_t i = 0; i < wt[ku].size(); ++i) { Wsum += ww[ku][i]; X += ww[ku][i] * wt[ku][i]; Y += ww[ku][i] * wl[ku][i]; }
        X /= Wsum;
        Y /= Wsum;
        for (size_t i = 0; i < wt[ku].size(); ++i) {
          Sxx += ww[ku][i] * (wt[ku][i] - X) * (wt[ku][i] - X);
          Sxy += ww[ku][i] * (wt[ku][i] - X) * (wl[ku][i] - Y);
        }
        const double est = Sxx > 0 ? -Sxy / Sxx : 0.0;
        if (std::isfinite(est)) sgk = std::clamp(est, 0.0, 0.3 * om[ku]);
        a0[ku] = std::exp(Y + sgk * X);
      }
    }
    sg[ku] = sgk;
  }
  return {std::move(sg), std::move(a0)};
}

bool adaptive_blocks(const Signal& s, const SignalLayout& L, const std::vector<DampedSinusoidStart>& start,
                     const DampedSinusoidOptions& o, const Blocks& fine, double f_ref, double fmax,
                     const DecayStart& d, double min_var, Blocks* adapted) {
  const int K = static_cast<int>(start.size());
  const double dt = L.step_s;
  const std::vector<double> &sg = d.sigma, &a0 = d.a0;
  // Where a mode has decayed below 3 % of the noise (with its decay rate taken 30 % slower, to be
  // safe), the data hold < 0.1 % of its information: the blocks there may be as long as the
  // fastest mode still present allows (the model stays exact; only that mode's remainder is lost).
  const double noise = min_var < 1e300 ? std::sqrt(min_var) : 0.0;
  std::vector<double> t_end(static_cast<size_t>(K), 1e300);
  double fmin = fmax;
  bool adaptive = false;
  for (int k = 0; k < K; ++k) {
    const size_t ku = static_cast<size_t>(k);
    fmin = std::min(fmin, start[ku].f_hz);
    const double A = a0[ku];
    if (sg[ku] > 0 && A > 0.03 * noise && noise > 0) {
      t_end[ku] = std::log(A / (0.03 * noise)) / (0.7 * sg[ku]);
      adaptive = adaptive || t_end[ku] < fine.tau.back();
    }
  }
  if (adaptive) {
    *adapted = make_blocks(s, L, f_ref, std::max(1, static_cast<int>(std::floor(1.0 / (fmin * dt * o.blocks_per_period)))),
                           [&](double t) {
                             double f = fmin;
                             for (int k = 0; k < K; ++k)
                               if (t - s.t_s.front() < t_end[static_cast<size_t>(k)]) f = std::max(f, start[static_cast<size_t>(k)].f_hz);
                             return std::max(1, static_cast<int>(std::floor(1.0 / (f * dt * o.blocks_per_period))));
                           });
  }
  return adaptive;
}

}  // namespace flexid::identify::sinusoid_detail
