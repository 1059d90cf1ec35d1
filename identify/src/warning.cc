#include "flexid/identify/warning.h"

#include <algorithm>

namespace flexid::identify {

const char* severity_name(Severity s) { return s == Severity::kUntrusted ? "untrusted" : "warning"; }

bool trusted(const std::vector<Warning>& warnings) {
  return std::none_of(warnings.begin(), warnings.end(),
                      [](const Warning& w) { return w.severity == Severity::kUntrusted; });
}

std::string untrusted_reason(const std::vector<Warning>& warnings) {
  std::string out;
  for (const Warning& w : warnings)
    if (w.severity == Severity::kUntrusted) out += (out.empty() ? "" : "; ") + w.text;
  return out;
}

}  // namespace flexid::identify
