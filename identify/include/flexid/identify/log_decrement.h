// Damping from the decay of the peaks: logarithmic decrement, damping-ratio relations, per-cycle
// and per-amplitude-band values.
#pragma once

#include <vector>

#include "flexid/identify/signal.h"

namespace flexid::identify {

/// zeta = delta / sqrt(4 pi^2 + delta^2): exact for x'' + 2 zeta w x' + w^2 x = 0, whose peaks one
/// damped period apart have the ratio exp(delta), delta = 2 pi zeta / sqrt(1 - zeta^2).
double zeta_from_log_decrement(double delta);
/// The small-damping form zeta = delta / (2 pi) (the paper's simplified expression).
double zeta_small_damping(double delta);
/// The paper's printed form zeta = delta/(2 pi) (1 + delta/(2 pi))^(-1/2): neither exact nor the
/// small-damping limit beyond first order (the exact one has (1 + (delta/(2 pi))^2)^(-1/2)). For comparison only.
double zeta_paper_printed(double delta);
/// delta = 2 pi zeta / sqrt(1 - zeta^2), the inverse of zeta_from_log_decrement.
double log_decrement_from_zeta(double zeta);
/// The paper's eq. (5): delta = ln(A_1 / A_n) / (n - 1) from the first and the n-th peak.
double log_decrement_two_peaks(double a1, double an, int n);
/// The paper's section 5.2 (plate): zeta = ln(z_1 / z_(n+1)) / (omega_n (t_(n+1) - t_1)).
double zeta_plate_formula(double z1, double zn1, double omega_n_rad_s, double t1_s, double tn1_s);

/// An extremum of one half-cycle: sub-sample time and height from a least-squares parabola through
/// the samples within +-30 degrees of phase around the largest |y|.
struct Peak {
  double t_s = 0.0;
  double value = 0.0;      ///< signed height
  size_t segment = 0;      ///< the gap-free segment it lies in
};

/// The half-cycle extrema of y (already stripped of offset, trend and other modes) oscillating near
/// f_hz: zero crossings with hysteresis `threshold` (e.g. 3 noise std) delimit the half-cycles; the
/// partial ones at the ends of each gap-free segment are left out, so no peak spans a gap.
std::vector<Peak> find_half_cycle_peaks(const Signal& signal, const SignalLayout& layout, const std::vector<double>& y,
                                        double f_hz, double threshold);

struct CycleDecrement {
  double t_s = 0.0;            ///< midway between the two peaks
  double amplitude = 0.0;      ///< geometric mean of the two heights
  double log_decrement = 0.0;  ///< ln(A_n / A_(n+2)), peaks of the same sign one cycle apart
  double f_hz = 0.0;           ///< 1 / (t_(n+2) - t_n)
};

struct AmplitudeBand {
  double amplitude_min = 0.0, amplitude_max = 0.0;
  int peaks = 0;
  double log_decrement = 0.0, log_decrement_std = 0.0;
  double zeta = 0.0, zeta_std = 0.0;
  double f_hz = 0.0, f_std_hz = 0.0;  ///< from the peak times
};

/// The decrement over a few consecutive cycles: damping against amplitude along a free decay.
struct DecrementWindow {
  double t_s = 0.0;        ///< the window's mean peak time
  double amplitude = 0.0;  ///< geometric mean of its peak heights
  int peaks = 0;
  double log_decrement = 0.0, log_decrement_std = 0.0;
  double zeta = 0.0, zeta_std = 0.0;
};

struct DecrementResult {
  int peaks = 0;
  double log_decrement = 0.0, log_decrement_std = 0.0;  ///< weighted regression of ln|A_n| on t_n
  double zeta = 0.0, zeta_std = 0.0;                    ///< exact relation
  double zeta_small_damping = 0.0, zeta_paper_printed = 0.0;
  double log_decrement_two_peaks = 0.0;  ///< eq. (5) from the first and last same-sign peaks of one segment
  double zeta_plate_formula = 0.0;       ///< section 5.2, same peaks
  std::vector<CycleDecrement> cycles;
  std::vector<AmplitudeBand> bands;
  int cycles_per_window = 0;             ///< of `windows`
  std::vector<DecrementWindow> windows;  ///< sliding_window_decrements
};

/// Sliding windows of 2 cycles_per_window + 1 consecutive half-cycle peaks of one gap-free segment
/// (cycles_per_window cycles), one cycle apart: in each, the weighted regression of ln|A_n| on t_n
/// (as log_decrement_from_peaks) gives delta and zeta with their standard errors. Windows overlap,
/// so neighbours are correlated: for a figure, not for a test of significance (use the bands).
std::vector<DecrementWindow> sliding_window_decrements(const std::vector<Peak>& peaks, double f_damped_hz,
                                                       int cycles_per_window = 4);

/// The decrement from half-cycle peaks of a mode with damped frequency f_damped_hz (the cycle
/// length that turns a decay rate into a decrement) and undamped omega_n (for the plate formula).
/// ln|A_n| = c - sigma t_n is fitted with weights A_n^2 (var ln A ~ noise^2 / A^2); delta = sigma / f_damped.
/// Bands: up to `max_bands` equal spans of ln A with >= 8 peaks each.
/// Throws std::invalid_argument with fewer than 4 peaks.
DecrementResult log_decrement_from_peaks(const std::vector<Peak>& peaks, double f_damped_hz, double omega_n_rad_s,
                                         int max_bands = 5);

}  // namespace flexid::identify
