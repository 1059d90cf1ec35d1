// The damped-sinusoid fit's blocks and start values: block averages, the linear amplitudes for fixed
// frequencies and decay rates, the decay rates from windowed linear fits, and the longer blocks
// after a mode has decayed. Internal to identify (damped_sinusoids.cc, damped_sinusoids_start.cc).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "flexid/identify/damped_sinusoids.h"
#include "flexid/identify/signal.h"

namespace flexid::identify::sinusoid_detail {

/// Block averages of the samples: centre (in frames from the reference), mean value, count.
struct Blocks {
  std::vector<double> tau;    // [s] from t_ref
  std::vector<double> mean;   // block mean of the signal
  std::vector<double> sqrtm;  // sqrt(m): the weight of a mean of m samples
  std::vector<int> m;
  std::vector<char> cont;     // the block follows the previous one by exactly M frames (both full)
  int M = 1;
  double step = 0.0;
};

/// Blocks of m(t) consecutive frames (m chosen at each block's first frame), never across a gap.
template <typename BlockLength>
Blocks make_blocks(const Signal& s, const SignalLayout& L, double f_ref, int M_max, const BlockLength& m_at) {
  Blocks b;
  b.M = M_max;
  b.step = L.step_s;
  b.tau.reserve(s.value.size() / static_cast<size_t>(M_max) + L.segments.size() + 1);
  double prev_centre = -1e300;
  int prev_m = 0, run = 0;
  for (const Segment& g : L.segments) {
    size_t i = 0;
    while (i < g.count) {
      const int want = std::clamp(m_at(s.t_s[g.first + i]), 1, M_max);
      const size_t k = std::min(static_cast<size_t>(want), g.count - i);
      double sum = 0;
      for (size_t j = 0; j < k; ++j) sum += s.value[g.first + i + j];
      const double centre = static_cast<double>(s.frame[g.first + i]) + 0.5 * static_cast<double>(k - 1);
      const int mi = static_cast<int>(k);
      b.tau.push_back((centre - f_ref) * L.step_s);
      b.mean.push_back(sum / static_cast<double>(k));
      b.sqrtm.push_back(std::sqrt(static_cast<double>(k)));
      b.m.push_back(mi);
      // Rotation from the previous block is exact when it is the same length and directly before;
      // re-anchored every 512 blocks against round-off.
      const bool c = mi == prev_m && centre - prev_centre == static_cast<double>(mi) && ++run % 512 != 0;
      b.cont.push_back(c ? 1 : 0);
      prev_centre = centre;
      prev_m = mi;
      i += k;
    }
  }
  return b;
}

struct LinearFit {
  Eigen::VectorXd x;     ///< c0, c1, then a_k, b_k
  double rss = 0;        ///< sum of m (model - mean)^2: per-sample units
  double samples = 0;    ///< sum of m
};

/// Linear least squares for (c0, c1, a_k, b_k) with fixed (omega_k, sigma_k) on blocks [lo, hi)
/// (the block factors H ~ 1 are ignored: start values only).
LinearFit linear_amplitudes(const Blocks& b, size_t lo, size_t hi, const std::vector<double>& om,
                            const std::vector<double>& sg);

/// Per mode, the windows where it stands above 3 standard errors: centre time, log amplitude, weight A^2.
struct DecayWindows {
  std::vector<std::vector<double>> t, log_a, weight;
  double min_var = 1e300;  ///< the smallest per-window residual variance (per-sample noise^2)
};

/// Linear fits (sigma = 0) in up to 8 consecutive windows of the blocks, down to 3 levels for a mode
/// seen in fewer than 3 windows.
DecayWindows decay_windows(const Blocks& b0, const std::vector<double>& om, int P);

/// Start decay rates [1/s] and the amplitudes at the first sample they imply (0 where not estimated).
struct DecayStart {
  std::vector<double> sigma, a0;
};

/// The decay rates from a weighted line through each mode's log window amplitudes (a given
/// start sigma >= 0 is kept).
DecayStart decay_rates(const std::vector<DampedSinusoidStart>& start, const std::vector<double>& om,
                       const DecayWindows& w);

/// Blocks as long as the fastest mode not yet below 3 % of the noise allows, into *adapted; false
/// (and *adapted untouched) when every mode lasts to the end of the fine blocks.
bool adaptive_blocks(const Signal& s, const SignalLayout& L, const std::vector<DampedSinusoidStart>& start,
                     const DampedSinusoidOptions& o, const Blocks& fine, double f_ref, double fmax,
                     const DecayStart& d, double min_var, Blocks* adapted);

}  // namespace flexid::identify::sinusoid_detail
