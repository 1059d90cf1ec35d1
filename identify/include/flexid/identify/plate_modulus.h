// Young's modulus of a plate from its measured first natural frequency: the ANCF plate model
// linearised about its static equilibrium under gravity (plate_modal.h), solved for E.
#pragma once

#include <vector>

#include "flexid/ancf/plate_experiment.h"
#include "flexid/ancf/plate_model.h"
#include "flexid/ancf/statics.h"
#include "flexid/identify/youngs_modulus.h"

namespace flexid::identify {

/// The plate's first natural frequency and its static equilibrium at one Young's modulus.
struct PlateFrequency {
  double f1_hz = 0.0;
  Eigen::Vector3d marker_m = Eigen::Vector3d::Zero();  ///< the marker at the equilibrium [m]
  int newton_iterations = 0;                           ///< of the static solve (0 without gravity)
};

/// f1 [Hz] of the spec's ANCF plate with Young's modulus E = E11 (E22 and E12 scaled by the same
/// factor s = E / spec.material.E11_pa, as the fit's stiffness factor does), linearised about its
/// static equilibrium under gravity and the tip body's weight:
///   s Q^e(q) = Q^g + Q^g_tip(q),   (K_t(q) - omega^2 M(q)) phi = 0,   f1 = omega_1 / (2 pi),
/// K_t = s K(q) - dQ^g_tip/dq. Without gravity the equilibrium is the flat plate. Throws
/// ancf::SimulationError when the equilibrium is not found or not stable.
PlateFrequency plate_first_frequency(const ancf::PlateSpec& spec, double youngs_modulus_pa,
                                     const ancf::StaticOptions& statics = ancf::PlateExperiment().simulation.statics);

struct PlateModulus {
  double youngs_modulus_pa = 0.0;
  double no_gravity_pa = 0.0;  ///< the first step: E_spec (f1 / f1(E_spec, no gravity))^2, exact without gravity
  double log_slope = 0.5;      ///< d ln f1 / d ln E at the solution (exactly 0.5 without gravity)
  int evaluations = 0;         ///< static solves + eigenproblems
  double marker_sag_m = 0.0;   ///< -y of the marker at the equilibrium
};

/// Solves plate_first_frequency(spec, E) = f1_hz for E. Without gravity the stiffness scales the
/// whole K while M stays, so omega ~ sqrt(E) and E = E_spec (f1 / f1(E_spec))^2 exactly (one
/// eigenproblem). With gravity that is the start of a safeguarded secant iteration on
/// g(ln E) = ln f1(E) - ln f1_measured (steps at most 0.7 in ln E, bisection inside a sign change
/// once one is bracketed) to |g| < 1e-7 (the static solve's tolerance, 1e-8 of the length, leaves
/// ~1e-9 of noise in ln f). Throws std::invalid_argument for f1 <= 0, std::runtime_error when it does
/// not converge in 40 evaluations, ancf::SimulationError from plate_first_frequency.
PlateModulus plate_youngs_modulus(const ancf::PlateSpec& spec, double f1_hz,
                                  const ancf::StaticOptions& statics = ancf::PlateExperiment().simulation.statics);

/// The estimates for ID.json: "ancf_plate_no_gravity" always, and "ancf_plate_gravity_equilibrium"
/// when gravity is not zero (then the best, last). std_pa is from f1's standard error only,
/// sigma_E / E = sigma_f / (f1 d ln f1 / d ln E); geometry tolerances are not propagated for the plate.
std::vector<ModulusEstimate> plate_youngs_modulus_estimates(
    const ancf::PlateSpec& spec, double f1_hz, double f1_std_hz,
    const ancf::StaticOptions& statics = ancf::PlateExperiment().simulation.statics);

}  // namespace flexid::identify
