// The `fit:` section of experiment.yaml and the fit's command-line flags, both from the table of the
// fit's unknowns (identify/fit_unknowns.h).
#pragma once

#include <string>
#include <vector>

#include "flexid/identify/fit_options.h"

namespace flexid::app {

/// The loss named by `name` (squared, huber, cauchy); false when unknown.
bool parse_loss(const std::string& name, identify::FitOptions::Loss* loss);

/// The options that add unknowns (the table's `option` column, each once): "beta", "time_shift",
/// "calibration", "tip_mass"; each is a `fit:` key and a `--fit-<option with - for _>` flag.
std::vector<std::string> fit_unknown_options();
/// A member of FitOptions that adds unknowns.
using FitFlag = bool identify::FitOptions::*;
/// The FitOptions flag of one of them.
FitFlag fit_option_flag(const std::string& option);

}  // namespace flexid::app
