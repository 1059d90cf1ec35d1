// Young's modulus from a measured first natural frequency, three ways, with standard errors.
#pragma once

#include <string>
#include <vector>

#include "flexid/ancf/cantilever.h"
#include "flexid/identify/modulus_estimate.h"

namespace flexid::identify {

/// E from the paper's eq. (2) for a bare clamped-free beam (beta L = 1.875104), tip body ignored [Pa].
double youngs_modulus_bare(const ancf::CantileverSpec& spec, double f1_hz);

/// E from the exact clamped-free frequency equation with the tip body (cantilever_frequency.h):
/// mass ratio mu = M / (rho A L), inertia ratio j = (J_com + M |c|^2) / (rho A L^3) about the beam end
/// (the coupling of a centre-of-mass offset with the translation is neglected). Gravity ignored [Pa].
double youngs_modulus_tip_body(const ancf::CantileverSpec& spec, double f1_hz);

/// Standard uncertainties (1 sigma) of the experiment's geometry and masses; 0 = exact.
struct SpecTolerances {
  double length_m = 0.0;
  double diameter_m = 0.0;
  double width_m = 0.0;
  double thickness_m = 0.0;
  double density_kg_m3 = 0.0;
  double tip_mass_kg = 0.0;
};


/// All estimates that apply: the bare formula always, the frequency equation when there is a tip
/// body, the gravity-aware one (ancf_modulus.h) when gravity is not zero. Sorted as listed.
std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1_hz, double f1_std_hz,
                                                      const SpecTolerances& tolerances = {});

}  // namespace flexid::identify
