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
/// f1_std_hz is f1's only component (statistical).
std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1_hz, double f1_std_hz,
                                                      const SpecTolerances& tolerances = {});
/// The same with each estimate's budget (ModulusEstimate::budget, parameter "youngs_modulus_pa"):
/// - each component of f1's budget (its parameter "f_hz": mode_budget.h) carried through dE/df,
///   sigma_E / E = sigma_f / (f1 d ln f1 / d ln E); a "model" component (the amplitude) exactly,
///   as the method's E at f1 + c minus its E at f1;
/// - each input's tolerance (B), dE/dp sigma_p by central differences of the method;
/// - discretisation (model), for the ANCF estimate: its E on twice the elements minus its E;
/// - formula (model), for every estimate but the last (the most complete model): the last one's E
///   minus its own, the effect of what the formula leaves out (gravity, the tip body).
std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1_hz,
                                                      const UncertaintyBudget& f1_budget,
                                                      const SpecTolerances& tolerances = {});
/// A budget of one parameter "f_hz" with one statistical component f1_std_hz.
UncertaintyBudget frequency_budget(double f1_std_hz);

}  // namespace flexid::identify
