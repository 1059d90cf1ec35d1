// Young's modulus from a measured first natural frequency, three ways, with standard errors.
#pragma once

#include <string>
#include <vector>

#include "flexid/ancf/cantilever.h"
#include "flexid/identify/modulus_estimate.h"
#include "flexid/identify/tolerances.h"

namespace flexid::identify {

/// E from the paper's eq. (2) for a bare clamped-free beam (beta L = 1.875104), tip body ignored [Pa].
double youngs_modulus_bare(const ancf::CantileverSpec& spec, double f1_hz);

/// E from the exact clamped-free frequency equation with the tip body (cantilever_frequency.h):
/// mass ratio mu = M / (rho A L), inertia ratio j = (J_com + M |c|^2) / (rho A L^3) about the beam end
/// (the coupling of a centre-of-mass offset with the translation is neglected). Gravity ignored [Pa].
double youngs_modulus_tip_body(const ancf::CantileverSpec& spec, double f1_hz);



/// All estimates that apply: the bare formula always, the frequency equation when there is a tip
/// body, the gravity-aware one (ancf_modulus.h) when gravity is not zero. Sorted as listed.
std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1_hz, double f1_std_hz,
                                                      const SpecTolerances& tolerances = {});

}  // namespace flexid::identify
