#include "warnings_json.h"

namespace flexid::app {

nlohmann::json warnings_json(const std::vector<identify::Warning>& warnings) {
  nlohmann::json a = nlohmann::json::array();
  for (const identify::Warning& w : warnings)
    a.push_back({{"code", w.code}, {"severity", identify::severity_name(w.severity)}, {"text", w.text},
                 {"concerns", w.concerns}});
  return a;
}

void add_warnings(const std::vector<identify::Warning>& warnings, nlohmann::json* j) {
  (*j)["warnings"] = warnings_json(warnings);
  (*j)["trusted"] = identify::trusted(warnings);
  if (!identify::trusted(warnings)) (*j)["untrusted_reason"] = identify::untrusted_reason(warnings);
}

}  // namespace flexid::app
