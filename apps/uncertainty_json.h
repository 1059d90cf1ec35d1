// identify::UncertaintyBudget in FIT.json and ID.json (docs/formats.md): `uncertainty` holds, for
// each estimate, its total and every component (name, kind, std in the estimate's unit, share of
// the variance; a type B input's value, tolerance and whether that is the default), and
// `uncertainty_method` how the budget was made.
#pragma once

#include <nlohmann/json.hpp>

#include "flexid/identify/uncertainty.h"

namespace flexid::app {

/// Sets j["uncertainty"] and j["uncertainty_method"] (nothing for an empty budget).
void add_uncertainty(const identify::UncertaintyBudget& budget, nlohmann::json* j);

/// "E 200.12 +- 0.93 GPa" style: value +- total with `digits` significant digits of the total.
std::string with_uncertainty(double value, double total, double scale, const char* unit);

}  // namespace flexid::app
