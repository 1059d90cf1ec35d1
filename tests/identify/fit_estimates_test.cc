// The fit's starting-value estimators (fit_estimates.h), each on signals of known truth written here.
#include "flexid/identify/fit_estimates.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

std::vector<double> times(double fs, double duration) {
  std::vector<double> t;
  for (int k = 0; k <= static_cast<int>(duration * fs); ++k) t.push_back(k / fs);
  return t;
}

// x(t) = offset + A exp(-sigma t) sin(2 pi t / T + phase).
std::vector<double> decaying(const std::vector<double>& t, double period, double sigma, double lag = 0.0) {
  std::vector<double> x;
  for (double s : t) x.push_back(0.3 + 0.01 * std::exp(-sigma * (s + lag)) * std::sin(2 * M_PI * (s + lag) / period + 0.4));
  return x;
}

// Upward crossings of the mean, linearly interpolated: at 500 samples per second of a 0.8 s period
// the interpolation error of a sine is ~(pi dt / T)^2 / 6 per crossing, far below 1e-5 of T. A
// decaying signal's mean lies ~1e-3 of the amplitude off its centre, and that level's crossings move
// as the amplitude shrinks: 2.6e-4 of T at 5 % decay per second (bound 5e-4).
TEST(FitEstimates, MeanCrossingPeriodOfADecayingSine) {
  const std::vector<double> t = times(500, 6.0);
  EXPECT_NEAR(mean_crossing_period(t, decaying(t, 0.8, 0.0)), 0.8, 0.8e-5);
  EXPECT_NEAR(mean_crossing_period(t, decaying(t, 0.8, 0.05)), 0.8, 0.8 * 5e-4);
  EXPECT_EQ(mean_crossing_period(t, std::vector<double>(t.size(), 1.0)), 0.0);  // no motion, no period
}

// The peak-to-peak amplitude of each cycle decays as exp(-sigma t): the slope of its log is -sigma
// (within 2 %: a cycle's extremes sit a fraction of a cycle apart).
TEST(FitEstimates, AmplitudeDecayRateIsTheEnvelopesSlope) {
  const std::vector<double> t = times(500, 8.0);
  EXPECT_NEAR(amplitude_decay_rate(t, decaying(t, 0.8, 0.12)), -0.12, 0.02 * 0.12);
  EXPECT_TRUE(std::isnan(amplitude_decay_rate(times(500, 1.5), decaying(times(500, 1.5), 0.8, 0.1))));
}

// A "simulation" whose period scales as s^-0.42 (a sagging structure: less than E^-1/2): the secant
// on ln(period) finds the factor that matches the measured period, s = 1.3, to 1e-3 in 5 runs.
TEST(FitEstimates, StiffnessFactorMatchesThePeriod) {
  const std::vector<double> t = times(500, 5.0);
  const std::vector<double> measured = decaying(t, 0.8 * std::pow(1.3, -0.42), 0.05);
  int runs = 0;
  auto simulated = [&](double s) {
    ++runs;
    return decaying(t, 0.8 * std::pow(s, -0.42), 0.05);
  };
  std::vector<std::string> log;
  const double s = estimate_stiffness_factor(simulated, t, measured, 1.0, &log);
  EXPECT_NEAR(s, 1.3, 1.3e-3);
  EXPECT_LE(runs, 6);
  EXPECT_FALSE(log.empty());
  // A simulation that fails beyond s = 1.1 stops the estimate there, and says so.
  auto failing = [&](double f) {
    if (f > 1.1) throw std::runtime_error("Newton did not converge");
    return simulated(f);
  };
  log.clear();
  const double stopped = estimate_stiffness_factor(failing, t, measured, 1.0, &log);
  EXPECT_LE(stopped, 1.1);
  EXPECT_NE(log.back().find("fails beyond"), std::string::npos) << log.back();
}

// A start 150 times too soft: five secant steps of at most 0.7 in ln s reach a factor of 33 only, so
// the estimate falls back to the coarse scan 4^k (period and amplitude: a release from a static tip
// force swings with an amplitude ~ 1/s) and goes on from the nearest grid point, 256, to s = 150
// (to 1e-3) and says why. A start whose simulation has no period in the window (4 s in a 2 s window
// at s = 1e-2 where the truth, s = 1, swings at 0.4 s) takes the same path.
TEST(FitEstimates, StiffnessFactorFallsBackToACoarseScan) {
  const std::vector<double> t = times(30, 8.0);  // 30 frames per second: 4 samples per period at s = 150
  auto swing = [&](double s) {
    std::vector<double> x;
    const double period = 2.0 * std::pow(s, -0.5), amplitude = 0.5 / s;
    for (double u : t) x.push_back(-0.1 + amplitude * std::exp(-0.05 * u) * std::cos(2 * M_PI * u / period));
    return x;
  };
  const std::vector<double> measured = swing(150.0);
  std::vector<std::string> log;
  std::string fallback;
  EXPECT_NEAR(estimate_stiffness_factor(swing, t, measured, 1.0, &log, &fallback), 150.0, 0.15);
  EXPECT_NE(fallback.find("% off"), std::string::npos) << fallback;
  bool scanned = false;
  for (const std::string& line : log) scanned |= line.find("coarse scan of E factors") != std::string::npos;
  EXPECT_TRUE(scanned);
  // Without the need, no scan: a start 30 % off is matched by the secant alone.
  fallback.clear();
  EXPECT_NEAR(estimate_stiffness_factor(swing, t, measured, 150.0 / 1.3, &log, &fallback), 150.0, 0.15);
  EXPECT_TRUE(fallback.empty()) << fallback;
  // In a 2 s window a structure 100 times too soft has no period (4 s): the scan again.
  const std::vector<double> t2 = times(30, 2.0);
  auto short_swing = [&](double s) {
    std::vector<double> x;
    for (double u : t2) x.push_back(0.5 / s * std::cos(2 * M_PI * u * std::sqrt(s) / 0.4));
    return x;
  };
  fallback.clear();
  EXPECT_NEAR(estimate_stiffness_factor(short_swing, t2, short_swing(1.0), 0.01, &log, &fallback), 1.0, 1e-3);
  EXPECT_NE(fallback.find("no period"), std::string::npos) << fallback;
}

// The lag that makes a predicted path lie on the measured one: 12.3 ms of a 3D motion, found on a
// 1 ms grid refined by a parabola to 1e-4 s.
TEST(FitEstimates, TimeShiftIsTheLeastSquaresLag) {
  const std::vector<double> t = times(250, 2.0);
  auto path = [](double s) {
    return Eigen::Vector3d(0.01 * std::sin(2 * M_PI * s / 0.9), 0.02 * std::cos(2 * M_PI * s / 0.9), 0.001 * s);
  };
  std::vector<Eigen::Vector3d> measured;
  for (double s : t) measured.push_back(path(s + 0.0123));
  EXPECT_NEAR(estimate_time_shift(path, t, measured, 3, 0.2, 1e-3, 2.0), 0.0123, 1e-4);
  // Bounded by the search range.
  EXPECT_NEAR(estimate_time_shift(path, t, measured, 3, 0.005, 1e-3, 2.0), 0.005, 1e-12);
}

// alpha from the decay: mass-proportional damping shrinks the envelope as exp(-alpha t / 2), so a
// track decaying at 0.06 1/s against a simulation at alpha 0.02 (decaying at 0.01 1/s) asks for
// alpha = 0.02 + 2 (0.06 - 0.01) = 0.12 (within the decay rates' 2 %).
TEST(FitEstimates, AlphaFromTheDecayRates) {
  const std::vector<double> t = times(500, 8.0);
  EXPECT_NEAR(estimate_alpha(t, decaying(t, 0.8, 0.06), decaying(t, 0.8, 0.01), 0.02), 0.12, 0.02 * 0.12);
  EXPECT_EQ(estimate_alpha(t, decaying(t, 0.8, 0.0), decaying(t, 0.8, 0.05), 0.02), 0.0);  // never below 0
}

}  // namespace
}  // namespace flexid::identify
