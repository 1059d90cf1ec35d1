// Young's modulus from a measured first natural frequency for any experiment (beam or plate): every
// estimate that applies, the best last.
#pragma once

#include <vector>

#include "flexid/ancf/experiments.h"
#include "flexid/identify/modulus_estimate.h"
#include "flexid/identify/youngs_modulus.h"

namespace flexid::identify {

/// The beam: youngs_modulus_estimates (youngs_modulus.h: the paper's eq. 2, the tip-body frequency
/// equation, the ANCF model about its gravity equilibrium), with the tolerances propagated. The
/// plate: the ANCF plate without and with gravity (ancf_modulus.h); the tolerances are not used.
std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::AnyExperiment& experiment, double f1_hz,
                                                      double f1_std_hz, const SpecTolerances& tolerances = {});
/// The same with f1's budget carried into each estimate's (youngs_modulus.h; the plate: f1's
/// components through dE/df, its inputs not yet propagated, listed in not_included).
std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::AnyExperiment& experiment, double f1_hz,
                                                      const UncertaintyBudget& f1_budget,
                                                      const SpecTolerances& tolerances = {});

}  // namespace flexid::identify
