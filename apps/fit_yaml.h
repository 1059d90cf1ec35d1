// The optional `fit:` section of experiment.yaml: what `flexid fit` varies and how.
#pragma once

#include <string>

#include "flexid/identify/fit.h"

namespace flexid::app {

/// Reads `fit:` from an experiment.yaml into options (unchanged where a key is absent):
///   fit:
///     beta: false              # also fit beta_s
///     time_shift: false        # also fit t0 (the release's time before frame 0)
///     calibration: false       # also fit a small rotation and offset of the calibration
///     tip_mass: false          # also fit the tip mass
///     initial_time_shift_s: 0.0
///     max_time_shift_s: 0.5
///     loss: squared            # squared, huber or cauchy
///     loss_scale_m: 1.0e-3
///     max_iterations: 50
///     estimates: true          # period / decay / lag estimates before the least squares
/// Throws InputError naming the file, line and key.
void read_fit_options(const std::string& file, identify::FitOptions* options);

/// The loss named by `name` (squared, huber, cauchy); false when unknown.
bool parse_loss(const std::string& name, identify::FitOptions::Loss* loss);

}  // namespace flexid::app
