// The Rayleigh constants of the identified modes, with their standard uncertainties.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flexid/identify/modal_identification.h"

namespace flexid::identify {

struct RayleighEstimate {
  double alpha_per_s = 0.0, alpha_std_per_s = 0.0;
  double beta_s = 0.0, beta_std_s = 0.0;
  std::vector<double> f_hz;  ///< the modes used
  std::string method;
};

/// From the two lowest modes that are not possible harmonics of mode 1 (the paper's eq. 4,
/// material.h: rayleigh_from_two_modes on omega_n and zeta of the fit), or, with one such mode,
/// mass-proportional damping only (alpha = 2 zeta omega, beta 0). Standard uncertainties propagated
/// from the modes' standard errors (omega, zeta of each, independent) by central differences of one
/// sigma (two modes) or exactly (one mode). Empty without a mode.
std::optional<RayleighEstimate> rayleigh_estimate(const std::vector<ModeReport>& modes);

}  // namespace flexid::identify
