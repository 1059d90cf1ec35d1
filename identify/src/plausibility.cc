#include "flexid/identify/plausibility.h"

#include <cmath>
#include <sstream>

namespace flexid::identify {

std::optional<Warning> implausible_modulus(double e, const std::string& source, const std::string& concerns) {
  if (std::isfinite(e) && e >= kMinPlausibleModulusPa && e <= kMaxPlausibleModulusPa) return std::nullopt;
  std::ostringstream s;
  s.precision(4);
  s << source << " gave E = " << e << " Pa, outside the range of solids (" << kMinPlausibleModulusPa << " to "
    << kMaxPlausibleModulusPa << " Pa)";
  return Warning{"implausible_modulus", Severity::kUntrusted, s.str(), concerns};
}

}  // namespace flexid::identify
