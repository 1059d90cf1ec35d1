// A least-squares fit (Ceres) of a sum of exponentially damped sinusoids plus a line to a signal
// with gaps: the frequencies and damping ratios of several modes at once, with standard errors.
#pragma once

#include <memory>
#include <vector>

#include "flexid/identify/signal.h"

namespace flexid::identify {

/// The model, tau = t - t_ref:
///   y(t) = c0 + c1 tau + sum_k exp(-sigma_k tau) (a_k cos(omega_k tau) + b_k sin(omega_k tau))
/// omega_k [rad/s] the damped circular frequency, sigma_k = zeta_k omega_n,k [1/s] the decay rate,
/// omega_n,k = sqrt(omega_k^2 + sigma_k^2) the undamped one, zeta_k = sigma_k / omega_n,k exactly,
/// log decrement delta_k = 2 pi sigma_k / omega_k (so zeta = delta / sqrt(4 pi^2 + delta^2)).
struct DampedSinusoidStart {
  double f_hz = 0.0;          ///< damped frequency guess (e.g. a spectral peak)
  double sigma_per_s = -1.0;  ///< decay-rate guess; < 0: estimated from the two halves of the record
};

struct DampedSinusoidOptions {
  /// Samples are averaged over blocks of m consecutive frames, m as large as keeps this many blocks
  /// per period of the fastest mode (block averaging of e^{st} only multiplies the complex amplitude
  /// by a known factor, so the model stays exact; the information lost is ~(2 pi / this)^2 / 12).
  double blocks_per_period = 16.0;
  int max_iterations = 50;
  /// The Levenberg–Marquardt implementation: Ceres' TinySolver (dense normal equations, its memory
  /// reused through a workspace) or a full ceres::Problem (chunked residual blocks, DENSE_NORMAL_CHOLESKY).
  enum class Solver { kTinySolver, kCeresProblem };
  Solver solver = Solver::kTinySolver;
};

/// Memory reused between fits (the Jacobian and the solver's storage): allocating it afresh for
/// every 100 000-sample track costs as much as the fit on a virtual machine.
class DampedSinusoidWorkspace {
 public:
  DampedSinusoidWorkspace();
  ~DampedSinusoidWorkspace();
  DampedSinusoidWorkspace(const DampedSinusoidWorkspace&) = delete;
  DampedSinusoidWorkspace& operator=(const DampedSinusoidWorkspace&) = delete;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

struct FittedMode {
  double f_hz = 0.0, f_std_hz = 0.0;                ///< undamped natural frequency omega_n / (2 pi)
  double f_damped_hz = 0.0;                         ///< omega / (2 pi)
  double omega_rad_s = 0.0, omega_std_rad_s = 0.0;  ///< omega_n
  double zeta = 0.0, zeta_std = 0.0;
  double log_decrement = 0.0, log_decrement_std = 0.0;
  double sigma_per_s = 0.0, sigma_std_per_s = 0.0;
  double amplitude = 0.0, amplitude_std = 0.0;      ///< sqrt(a^2 + b^2) at the first sample [signal unit]
  double a = 0.0, b = 0.0;                          ///< cosine and sine amplitudes at t_ref
  /// The standard errors again from the Newey-West covariance of the block residuals
  /// (robust_covariance.h: holds when the residuals are correlated from block to block, as tracker
  /// noise and a model that is not exactly a sum of damped sinusoids make them).
  double f_std_robust_hz = 0.0, zeta_std_robust = 0.0, log_decrement_std_robust = 0.0, sigma_std_robust_per_s = 0.0;
  int start_index = 0;  ///< the entry of `start` this mode was fitted from (the modes are sorted by frequency)
};

struct DampedSinusoidFit {
  std::vector<FittedMode> modes;  ///< sorted by frequency
  double t_ref_s = 0.0;      ///< the first sample's time
  double offset = 0.0, slope_per_s = 0.0;
  double noise_std = 0.0;    ///< per-sample residual standard deviation (the standard errors rest on it)
  int block_length = 1;      ///< m
  int blocks = 0;
  int robust_bandwidth = 0;  ///< the Newey-West bandwidth of the robust standard errors [blocks]
  int iterations = 0;
  bool converged = false;
  /// The fitted model at time t (the mode set `only` when >= 0, with neither line nor other modes).
  double evaluate(double t_s, int only = -1) const;
  /// Mode k's values at every sample of `signal` (sampled every step_s), by rotation from frame to frame.
  void mode_values(const Signal& signal, double step_s, int k, std::vector<double>* out) const;
};

/// Fits the model to the signal, starting from `start` (one entry per mode). Standard errors from
/// the Gauss–Newton covariance s^2 (J^T J)^-1 at the solution (white noise assumed; s^2 from the
/// residuals), and robust ones from the Newey-West sandwich (FittedMode::*_robust). Throws std::invalid_argument for an empty start or too few samples.
DampedSinusoidFit fit_damped_sinusoids(const Signal& signal, const SignalLayout& layout,
                                       const std::vector<DampedSinusoidStart>& start,
                                       const DampedSinusoidOptions& options = {},
                                       DampedSinusoidWorkspace* workspace = nullptr);

}  // namespace flexid::identify
