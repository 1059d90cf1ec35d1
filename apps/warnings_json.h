// identify::Warning in ID.json and FIT.json: `warnings` [{code, severity, text, concerns}],
// `trusted`, and `untrusted_reason` when it is not.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "flexid/identify/warning.h"

namespace flexid::app {

nlohmann::json warnings_json(const std::vector<identify::Warning>& warnings);

/// Sets j["warnings"], j["trusted"] and, when not trusted, j["untrusted_reason"].
void add_warnings(const std::vector<identify::Warning>& warnings, nlohmann::json* j);

}  // namespace flexid::app
