// A doubt about a result, attached to the number it concerns: what identify and the fit tell the
// user beside their values (ID.json / FIT.json `warnings`, the report's notes, stderr).
#pragma once

#include <string>
#include <vector>

namespace flexid::identify {

enum class Severity {
  kWarning,    ///< the number stands, with a caveat
  kUntrusted,  ///< the result ran but cannot be trusted (the command exits with code 3)
};

struct Warning {
  std::string code;  ///< stable identifier: "harmonic", "not_converged", "at_bound", ...
  Severity severity = Severity::kWarning;
  std::string text;      ///< one sentence for a person
  std::string concerns;  ///< the key of the number it is about ("youngs_modulus_pa", "modes[1]"); "" = all
};

/// "warning" or "untrusted".
const char* severity_name(Severity s);

/// True when no warning is of severity kUntrusted.
bool trusted(const std::vector<Warning>& warnings);

/// The untrusted warnings' texts joined by "; " (the one line a command prints); "" when trusted.
std::string untrusted_reason(const std::vector<Warning>& warnings);

}  // namespace flexid::identify
