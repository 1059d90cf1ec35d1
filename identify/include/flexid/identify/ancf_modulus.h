// Young's modulus from a measured first natural frequency by the experiment's own ANCF model (beam
// or plate): its first eigenfrequency, linearised about the static equilibrium under gravity, solved
// for E.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/statics.h"
#include "flexid/identify/youngs_modulus.h"

namespace flexid::identify {

/// The first natural frequency of a structure and its static equilibrium at one Young's modulus.
struct AncfFrequency {
  double f1_hz = 0.0;
  Eigen::Vector3d marker_m = Eigen::Vector3d::Zero();  ///< the marker at the equilibrium [m] (beam: z = 0)
  int newton_iterations = 0;                           ///< of the static solve (0 without gravity)
};

/// f1 [Hz] of the spec's ANCF model (any model of ancf/structure.h, named explicitly:
/// ancf_first_frequency<ancf::PlateModel>(spec, E)) with Young's modulus E (the other moduli scaled
/// by the same factor s = E / E_spec, as the fit's stiffness factor does), linearised about its
/// static equilibrium under gravity and the tip body's weight:
///   s Q^e(q) = Q^g + Q^g_tip(q),   (K_t(q) - omega^2 M(q)) phi = 0,   f1 = omega_1 / (2 pi),
/// K_t = s K(q) - dQ^g_tip/dq. Without gravity the equilibrium is the undeformed structure.
/// Throws ancf::SimulationError when the equilibrium is not found or not stable.
template <class Model>
AncfFrequency ancf_first_frequency(const typename Model::Spec& spec, double youngs_modulus_pa,
                                   const ancf::StaticOptions& statics = Model::default_simulation().statics);

struct AncfModulus {
  double youngs_modulus_pa = 0.0;
  double no_gravity_pa = 0.0;  ///< the first step: E_spec (f1 / f1(E_spec, no gravity))^2, exact without gravity
  double log_slope = 0.5;      ///< d ln f1 / d ln E at the solution (exactly 0.5 without gravity)
  int evaluations = 0;         ///< static solves + eigenproblems
  double marker_sag_m = 0.0;   ///< -y of the marker at the equilibrium
};

/// Solves ancf_first_frequency<Model>(spec, E) = f1_hz for E. Without gravity the stiffness scales
/// the whole K while M stays, so omega ~ sqrt(E) and E = E_spec (f1 / f1(E_spec))^2 exactly (one
/// eigenproblem). With gravity a safeguarded secant iteration from E_spec on
/// g(ln E) = ln f1(E) - ln f1_measured (steps at most 0.7 in ln E, bisection inside a sign change
/// once one is bracketed) to |g| < max(1e-8, 10 statics.tolerance) (the static solve's tolerance
/// leaves noise of that order in ln f); log_slope by a step of 1e-3 in ln E from the root (one more
/// eigenproblem: a last secant step can be too short for it). Throws std::invalid_argument for f1 <= 0, std::runtime_error
/// when it does not converge in 40 evaluations, ancf::SimulationError from the model.
template <class Model>
AncfModulus ancf_youngs_modulus(const typename Model::Spec& spec, double f1_hz,
                                const ancf::StaticOptions& statics = Model::default_simulation().statics);

/// The estimates for ID.json from the ANCF model: "<prefix>_no_gravity" when `with_no_gravity`, and
/// "<prefix>_gravity_equilibrium" when gravity is not zero (then the best, last), prefix "ancf" for
/// the beam and "ancf_plate" for the plate. std_pa is from f1's standard error only,
/// sigma_E / E = sigma_f / (f1 d ln f1 / d ln E).
template <class Model>
std::vector<ModulusEstimate> ancf_modulus_estimates(const typename Model::Spec& spec, double f1_hz, double f1_std_hz,
                                                    const ancf::StaticOptions& statics, bool with_no_gravity);

}  // namespace flexid::identify
