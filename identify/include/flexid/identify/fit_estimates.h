// The fit's starting-value estimates, each a named estimator on plain signals: the period (E), the
// lag (t0) and the decay (alpha). The fit runs them before the least squares (fit_stages.h) so that
// Ceres starts inside the basin of the right minimum.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flexid::identify {

/// The mean oscillation period [s] of a sampled signal from its upward crossings of the mean (with
/// hysteresis of 10 % of the standard deviation, linearly interpolated); 0 when fewer than two.
double mean_crossing_period(const std::vector<double>& t_s, const std::vector<double>& value);

/// The slope of ln(peak-to-peak amplitude) of the cycles against time [1/s]; NaN with < 3 cycles.
double amplitude_decay_rate(const std::vector<double>& t_s, const std::vector<double>& value);

/// The stiffness factor s that makes the simulated signal's period equal the measured one: secant
/// steps on ln(period) against ln(s) from s_start, the first with the slope -1/2 of a linear structure
/// (period ~ E^-1/2; gravity and large deflection make the true slope smaller), at most 5 simulations
/// and steps of at most 0.7 in ln s; a step into parameters that cannot be simulated is halved up to
/// 4 times. `simulated(s)` returns the simulated signal at the measured times (it throws when the
/// simulation fails). When that does not end within 2 % of the measured period (too few cycles in
/// the window at that E, aliasing of a far too stiff start, a start beyond five steps), a coarse
/// scan of s_start 4^k, k = -4..4, takes the factor whose simulated period is nearest, and the
/// secant goes on from there; *fallback (when given) then says why. Returns s_start when the track
/// has no period. Every step is logged.
double estimate_stiffness_factor(const std::function<std::vector<double>(double)>& simulated,
                                 const std::vector<double>& t_s, const std::vector<double>& measured, double s_start,
                                 std::vector<std::string>* log, std::string* fallback = nullptr);

/// The lag [s] in [-max_lag_s, max_lag_s] minimising sum_k |predicted(t_k + lag) - measured_k|^2 (the
/// first `dimensions` coordinates) over the samples with t_k <= window_end_s (at least 8): a grid of
/// step_s refined by a parabola through the best three.
double estimate_time_shift(const std::function<Eigen::Vector3d(double)>& predicted, const std::vector<double>& t_s,
                           const std::vector<Eigen::Vector3d>& measured, int dimensions, double max_lag_s,
                           double step_s, double window_end_s);

/// Mass-proportional damping shrinks the envelope as exp(-alpha t / 2): alpha_now + 2 (decay rate of
/// the simulated signal - that of the measured one), at least 0. NaN when either has < 3 cycles.
double estimate_alpha(const std::vector<double>& t_s, const std::vector<double>& measured,
                      const std::vector<double>& simulated, double alpha_now);

}  // namespace flexid::identify
