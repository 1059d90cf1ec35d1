#include "flexid/identify/material.h"

#include <cmath>
#include <stdexcept>

namespace flexid::identify {

double youngs_modulus_from_frequency(double omega_rad_s, double lambda, double density_kg_m3, double area_m2,
                                     double length_m, double second_moment_m4) {
  if (!(omega_rad_s > 0 && lambda > 0 && density_kg_m3 > 0 && area_m2 > 0 && length_m > 0 && second_moment_m4 > 0))
    throw std::invalid_argument("Young's modulus from a frequency: every input must be positive");
  return omega_rad_s * omega_rad_s * density_kg_m3 * area_m2 * std::pow(length_m, 4) /
         (std::pow(lambda, 4) * second_moment_m4);
}

Rayleigh rayleigh_from_two_modes(double w1, double z1, double w2, double z2) {
  if (!(w1 > 0 && w2 > 0) || w1 == w2) throw std::invalid_argument("Rayleigh damping: two distinct positive frequencies");
  const double d = w2 * w2 - w1 * w1;
  return {2.0 * w1 * w2 * (z1 * w2 - z2 * w1) / d, 2.0 * (z2 * w2 - z1 * w1) / d};
}

Rayleigh rayleigh_from_one_mode(double w, double z) {
  if (!(w > 0)) throw std::invalid_argument("Rayleigh damping: the frequency must be positive");
  return {2.0 * z * w, 0.0};
}

}  // namespace flexid::identify
