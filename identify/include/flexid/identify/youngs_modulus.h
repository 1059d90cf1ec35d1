// Young's modulus from a measured first natural frequency, three ways, with standard errors.
#pragma once

#include <string>
#include <vector>

#include "flexid/ancf/cantilever.h"

namespace flexid::identify {

/// E from the paper's eq. (2) for a bare clamped-free beam (beta L = 1.875104), tip body ignored [Pa].
double youngs_modulus_bare(const ancf::CantileverSpec& spec, double f1_hz);

/// E from the exact clamped-free frequency equation with the tip body (cantilever_frequency.h):
/// mass ratio mu = M / (rho A L), inertia ratio j = (J_com + M |c|^2) / (rho A L^3) about the beam end
/// (the coupling of a centre-of-mass offset with the translation is neglected). Gravity ignored [Pa].
double youngs_modulus_tip_body(const ancf::CantileverSpec& spec, double f1_hz);

/// The lowest natural frequency [Hz] of the spec's ANCF model with Young's modulus E, linearised about
/// its static equilibrium under gravity (the sag's geometric stiffening included). Throws
/// ancf::SimulationError when there is no stable equilibrium.
double first_frequency_gravity_aware(const ancf::CantileverSpec& spec, double youngs_modulus_pa);

struct GravityAwareModulus {
  double youngs_modulus_pa = 0.0;
  double log_slope = 0.0;     ///< d ln f1 / d ln E at the solution (0.5 without gravity)
  int evaluations = 0;        ///< static solves + eigenproblems
  double tip_sag_m = 0.0;     ///< -y of the beam tip at the equilibrium
};

/// Solves first_frequency_gravity_aware(spec, E) = f1_hz for E by the secant method in ln E from
/// e_start (e.g. the tip-body formula), to a relative frequency mismatch below 1e-8 (E to ~3e-8).
/// Throws std::runtime_error when it does not converge in 40 evaluations.
GravityAwareModulus youngs_modulus_gravity_aware(const ancf::CantileverSpec& spec, double f1_hz, double e_start_pa);

/// Standard uncertainties (1 sigma) of the experiment's geometry and masses; 0 = exact.
struct SpecTolerances {
  double length_m = 0.0;
  double diameter_m = 0.0;
  double width_m = 0.0;
  double thickness_m = 0.0;
  double density_kg_m3 = 0.0;
  double tip_mass_kg = 0.0;
};

struct ModulusEstimate {
  std::string method;                  ///< "eq2_bare_cantilever", "frequency_equation_tip_body", "ancf_gravity_equilibrium"
  std::string description;
  double youngs_modulus_pa = 0.0;
  double std_pa = 0.0;                 ///< the two below in quadrature
  double std_from_frequency_pa = 0.0;  ///< from f1's standard error
  double std_from_geometry_pa = 0.0;   ///< from the tolerances, by central differences of the method
};

/// All estimates that apply: the bare formula always, the frequency equation when there is a tip
/// body, the gravity-aware one when gravity is not zero. Sorted as listed.
std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::CantileverSpec& spec, double f1_hz, double f1_std_hz,
                                                      const SpecTolerances& tolerances = {});

}  // namespace flexid::identify
