// Young's modulus from a natural frequency, and the Rayleigh constants from two modes.
#pragma once

namespace flexid::identify {

/// The paper's eq. (2): E = omega^2 rho A L^4 / ((beta L)^4 I) [Pa], for omega [rad/s],
/// lambda = beta L of the mode, density [kg/m^3], area A [m^2], length L [m], second moment I [m^4].
double youngs_modulus_from_frequency(double omega_rad_s, double lambda, double density_kg_m3, double area_m2,
                                     double length_m, double second_moment_m4);

/// Rayleigh damping D = alpha M + beta K matching the damping ratios of two modes (the paper's eq. 4):
///   alpha = 2 w1 w2 (z1 w2 - z2 w1) / (w2^2 - w1^2),   beta = 2 (z2 w2 - z1 w1) / (w2^2 - w1^2),
/// from zeta_i = alpha / (2 w_i) + beta w_i / 2.
struct Rayleigh {
  double alpha_per_s = 0.0;
  double beta_s = 0.0;
};
Rayleigh rayleigh_from_two_modes(double omega1_rad_s, double zeta1, double omega2_rad_s, double zeta2);

/// Mass-proportional damping only, from one mode: alpha = 2 zeta omega.
Rayleigh rayleigh_from_one_mode(double omega_rad_s, double zeta);

}  // namespace flexid::identify
