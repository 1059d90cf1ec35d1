// Limits outside which an identified or fitted number is physically absurd for a structure of
// engineering material (the result then cannot be trusted, whatever its standard error says).
#pragma once

#include <optional>
#include <string>

#include "flexid/identify/warning.h"

namespace flexid::identify {

/// Young's moduli of solids in use span about 1e6 Pa (soft elastomers) to 1.2e12 Pa (diamond).
inline constexpr double kMinPlausibleModulusPa = 1.0e6;
inline constexpr double kMaxPlausibleModulusPa = 1.0e13;

/// An untrusted warning ("implausible_modulus", concerning `concerns`) when E is not finite or lies
/// outside [kMinPlausibleModulusPa, kMaxPlausibleModulusPa]; what gave it (`source`) is named.
std::optional<Warning> implausible_modulus(double youngs_modulus_pa, const std::string& source,
                                           const std::string& concerns = "youngs_modulus_pa");

}  // namespace flexid::identify
