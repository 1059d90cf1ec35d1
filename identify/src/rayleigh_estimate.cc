#include "flexid/identify/rayleigh_estimate.h"

#include <cmath>

#include "flexid/identify/material.h"

namespace flexid::identify {

std::optional<RayleighEstimate> rayleigh_estimate(const std::vector<ModeReport>& all) {
  // Modes flagged as possible harmonics of mode 1 are not structural modes: left out.
  std::vector<FittedMode> modes;
  for (const ModeReport& m : all)
    if (!m.possible_harmonic) modes.push_back(m.fit);
  if (modes.empty()) return std::nullopt;
  RayleighEstimate r;
  if (modes.size() == 1) {
    const FittedMode& a = modes[0];
    const Rayleigh one = rayleigh_from_one_mode(a.omega_rad_s, a.zeta);
    r.alpha_per_s = one.alpha_per_s;
    r.alpha_std_per_s = 2 * std::hypot(a.zeta * a.omega_std_rad_s, a.omega_rad_s * a.zeta_std);
    r.method = "mass-proportional only: alpha = 2 zeta1 omega1 (one mode)";
    r.f_hz = {a.f_hz};
    return r;
  }
  const FittedMode &a = modes[0], &b = modes[1];
  auto f = [](const std::vector<double>& x) { return rayleigh_from_two_modes(x[0], x[1], x[2], x[3]); };
  const std::vector<double> x0 = {a.omega_rad_s, a.zeta, b.omega_rad_s, b.zeta};
  const std::vector<double> sd = {a.omega_std_rad_s, a.zeta_std, b.omega_std_rad_s, b.zeta_std};
  const Rayleigh two = f(x0);
  double va = 0, vb = 0;
  for (size_t i = 0; i < 4; ++i) {
    if (!(sd[i] > 0)) continue;
    std::vector<double> p = x0, m = x0;
    p[i] += sd[i];
    m[i] -= sd[i];
    const Rayleigh rp = f(p), rm = f(m);
    va += std::pow(0.5 * (rp.alpha_per_s - rm.alpha_per_s), 2);
    vb += std::pow(0.5 * (rp.beta_s - rm.beta_s), 2);
  }
  r.alpha_per_s = two.alpha_per_s;
  r.beta_s = two.beta_s;
  r.alpha_std_per_s = std::sqrt(va);
  r.beta_std_s = std::sqrt(vb);
  r.method = "eq. (4) from the two lowest modes that are not possible harmonics (omega_n, zeta of the fit)";
  r.f_hz = {a.f_hz, b.f_hz};
  return r;
}

}  // namespace flexid::identify
