// Shared fixtures of the ANCF tests: the paper's beam and helpers on marker paths.
#pragma once

#include <cmath>
#include <cstdlib>
#include <vector>

#include "flexid/ancf/experiments.h"
#include "flexid/ancf/simulate.h"

namespace flexid::ancf::testing {

/// True under the ASan + UBSan CI build (FLEXID_SANITIZED=1), where the heaviest checks are shortened.
inline bool sanitized() {
  const char* s = std::getenv("FLEXID_SANITIZED");
  return s && s[0] == '1';
}

/// The paper's wire: L = 0.4 m, d = 1 mm, rho = 7850 kg/m^3, E = 200 GPa, clamped along +x, with an
/// optional 20 g point mass at the tip (no offset, no rotary inertia), gravity 9.81 along -y.
inline CantileverSpec paper_beam(int elements = 8, double tip_mass_kg = 0.020, double gravity = 9.81) {
  CantileverSpec b;
  b.length_m = 0.4;
  b.section = CrossSection::circle(1e-3);
  b.density_kg_m3 = 7850;
  b.youngs_modulus_pa = 2e11;
  b.elements = elements;
  if (tip_mass_kg > 0) b.tip_body = TipBodySpec{tip_mass_kg, {0, 0}, 0.0};
  b.gravity_m_s2 = Eigen::Vector2d(0, -gravity);
  return b;
}

/// The paper's case released straight at rest: duration [s], step [s], generalized-alpha rho_inf 0.9.
inline BeamExperiment paper_release(double duration_s, double step_s = 1e-3, int elements = 8) {
  BeamExperiment ex;
  ex.structure = paper_beam(elements);
  ex.simulation.duration_s = duration_s;
  ex.simulation.integrator.step_s = step_s;
  return ex;
}

/// Index of the sample at time t (the path is sampled every step from t = 0).
template <typename T>
size_t index_at(const MarkerPath<T, 2>& p, double t) {
  size_t best = 0;
  for (size_t i = 0; i < p.t_s.size(); ++i)
    if (std::abs(p.t_s[i] - t) < std::abs(p.t_s[best] - t)) best = i;
  return best;
}

/// Frequency [Hz] of the largest peak of the Hann-windowed discrete-time Fourier transform of
/// x (uniform step dt, mean removed) in [f_lo, f_hi]: a grid search refined by golden section.
inline double spectral_peak_hz(const std::vector<double>& x, double dt, double f_lo, double f_hi) {
  const size_t n = x.size();
  double mean = 0;
  for (double v : x) mean += v;
  mean /= n;
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i) w[i] = (x[i] - mean) * (0.5 - 0.5 * std::cos(2 * M_PI * i / (n - 1)));
  auto power = [&](double f) {
    double re = 0, im = 0;
    const double c = 2 * M_PI * f * dt;
    for (size_t i = 0; i < n; ++i) {
      re += w[i] * std::cos(c * i);
      im -= w[i] * std::sin(c * i);
    }
    return re * re + im * im;
  };
  const int grid = 200;
  double best_f = f_lo, best_p = -1;
  for (int k = 0; k <= grid; ++k) {
    const double f = f_lo + (f_hi - f_lo) * k / grid;
    const double p = power(f);
    if (p > best_p) best_p = p, best_f = f;
  }
  double a = best_f - (f_hi - f_lo) / grid, b = best_f + (f_hi - f_lo) / grid;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 40; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (power(c) > power(d)) b = d; else a = c;
  }
  return 0.5 * (a + b);
}

}  // namespace flexid::ancf::testing
