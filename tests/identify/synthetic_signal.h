// Seeded synthetic damped sinusoids in white noise, and their Cramér–Rao bound, written
// independently of identify/ (own model, own numerical derivatives).
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "flexid/identify/signal.h"

namespace flexid::identify::testing {

struct TrueMode {
  double f_hz;       ///< undamped natural frequency
  double zeta;
  double amplitude;  ///< at t = 0
  double phase_rad;
};

/// x(t) = sum A e^{-zeta wn t} cos(wd t + phi), wd = wn sqrt(1 - zeta^2).
inline double clean_value(const std::vector<TrueMode>& modes, double t) {
  double y = 0;
  for (const TrueMode& m : modes) {
    const double wn = 2 * M_PI * m.f_hz, wd = wn * std::sqrt(1 - m.zeta * m.zeta);
    y += m.amplitude * std::exp(-m.zeta * wn * t) * std::cos(wd * t + m.phase_rad);
  }
  return y;
}

/// n samples at rate fs plus an offset, with white Gaussian noise of the standard deviation that
/// gives the signal-to-noise ratio snr_db = 10 log10(mean(x^2) / noise^2) over the record.
inline Signal make_signal(const std::vector<TrueMode>& modes, double fs, size_t n, double snr_db, unsigned seed,
                          double offset = 0.0, double* noise_std = nullptr) {
  Signal s;
  double p = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    s.t_s.push_back(t);
    s.frame.push_back(static_cast<long>(i));
    const double v = clean_value(modes, t);
    s.value.push_back(v + offset);
    p += v * v;
  }
  const double sd = std::isfinite(snr_db) ? std::sqrt(p / static_cast<double>(n) / std::pow(10.0, snr_db / 10)) : 0.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  if (sd > 0)
    for (double& v : s.value) v += sd * g(rng);
  if (noise_std) *noise_std = sd;
  return s;
}

/// The Cramér–Rao standard deviations of (f_n [Hz], zeta) of each mode for the model
/// c0 + c1 t + sum e^{-s_k t}(a_k cos w_k t + b_k sin w_k t) sampled at the signal's times with white
/// noise noise_std: the inverse Fisher matrix J^T J / noise^2, J by central differences.
inline std::vector<std::pair<double, double>> cramer_rao(const std::vector<TrueMode>& modes, const Signal& s,
                                                         double noise_std) {
  const int K = static_cast<int>(modes.size()), P = 2 + 4 * K;
  Eigen::VectorXd th(P);
  th[0] = 0;
  th[1] = 0;
  for (int k = 0; k < K; ++k) {
    const TrueMode& m = modes[static_cast<size_t>(k)];
    const double wn = 2 * M_PI * m.f_hz;
    th[2 + 4 * k] = wn * std::sqrt(1 - m.zeta * m.zeta);
    th[3 + 4 * k] = m.zeta * wn;
    th[4 + 4 * k] = m.amplitude * std::cos(m.phase_rad);
    th[5 + 4 * k] = -m.amplitude * std::sin(m.phase_rad);
  }
  auto model = [&](const Eigen::VectorXd& p, double t) {
    double y = p[0] + p[1] * t;
    for (int k = 0; k < K; ++k)
      y += std::exp(-p[3 + 4 * k] * t) * (p[4 + 4 * k] * std::cos(p[2 + 4 * k] * t) + p[5 + 4 * k] * std::sin(p[2 + 4 * k] * t));
    return y;
  };
  Eigen::MatrixXd J(static_cast<Eigen::Index>(s.t_s.size()), P);
  for (int j = 0; j < P; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(th[j]));
    Eigen::VectorXd a = th, b = th;
    a[j] += h;
    b[j] -= h;
    for (size_t i = 0; i < s.t_s.size(); ++i)
      J(static_cast<Eigen::Index>(i), j) = (model(a, s.t_s[i]) - model(b, s.t_s[i])) / (2 * h);
  }
  const Eigen::MatrixXd C = (J.transpose() * J).inverse() * noise_std * noise_std;
  std::vector<std::pair<double, double>> out;
  for (int k = 0; k < K; ++k) {
    const double w = th[2 + 4 * k], sg = th[3 + 4 * k], wn = std::hypot(w, sg);
    Eigen::Vector2d gf(w / wn / (2 * M_PI), sg / wn / (2 * M_PI));
    Eigen::Vector2d gz(-sg * w / (wn * wn * wn), w * w / (wn * wn * wn));
    Eigen::Matrix2d C2;
    C2 << C(2 + 4 * k, 2 + 4 * k), C(2 + 4 * k, 3 + 4 * k), C(3 + 4 * k, 2 + 4 * k), C(3 + 4 * k, 3 + 4 * k);
    out.emplace_back(std::sqrt(gf.dot(C2 * gf)), std::sqrt(gz.dot(C2 * gz)));
  }
  return out;
}

inline bool sanitized() {
  const char* v = std::getenv("FLEXID_SANITIZED");
  return v && v[0] == '1';
}

}  // namespace flexid::identify::testing
