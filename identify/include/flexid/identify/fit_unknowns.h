// The table of a fit's unknowns: one row per unknown drives the layout of the parameter vector, the
// names and units in FitSummary and FIT.json, the bounds, and the options that add it.
#pragma once

#include <string>
#include <vector>

#include "flexid/identify/fit_options.h"

namespace flexid::identify {

enum class FitUnknown { kYoungsModulus, kAlpha, kBeta, kTimeShift, kRotation, kOffsetX, kOffsetY, kTipMass };

/// How an unknown is held inside the fit: value_si = internal * scale, scale by kind.
enum class FitScale {
  kSi,          ///< as it is (alpha [1/s], t0 [s], rotation [rad], offsets [m])
  kStartValue,  ///< as a factor of the experiment's value (E, tip mass): well scaled, bound > 0
  kMilli,       ///< in thousandths (beta in ms: its column is then of the size of alpha's)
};

struct FitUnknownInfo {
  FitUnknown id;
  const char* name;         ///< FitParameter::name and the FIT.json key: "youngs_modulus_pa"
  const char* std_name;     ///< its standard uncertainty's FIT.json key: "youngs_modulus_std_pa"
  const char* unit;         ///< "Pa"
  const char* option;       ///< the `fit:` key and `--fit-<option>` flag that add it ("" when always fitted)
  bool FitOptions::*enabled;  ///< the option that adds it (nullptr: always fitted)
  bool simulated;           ///< enters the simulation (a derivative part of its Jets), else only the comparison
  FitScale scale;
  double (*lower)(const FitOptions&);  ///< bounds in internal units
  double (*upper)(const FitOptions&);
  const char* description;
};

/// Every unknown, in the order of the parameter vector.
const std::vector<FitUnknownInfo>& fit_unknown_table();
const FitUnknownInfo& fit_unknown_info(FitUnknown id);
/// The unknowns these options fit, in table order.
std::vector<FitUnknown> fitted_unknowns(const FitOptions& options);
/// Their names (FitSummary::parameters' order).
std::vector<std::string> fit_unknown_names(const FitOptions& options);

}  // namespace flexid::identify
