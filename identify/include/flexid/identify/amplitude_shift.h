// How far a free decay's frequency and damping, measured at its amplitude, lie from the
// structure's linear (small-vibration) values: the experiment's own nonlinear model, released as
// the experiment says, measured the way the track is.
#pragma once

#include <string>

#include "flexid/ancf/experiments.h"
#include "flexid/identify/damped_sinusoids.h"
#include "flexid/identify/modal_identification.h"

namespace flexid::identify {

/// The shifts of a linear estimate that the amplitude causes, on the model:
///   f_shift = f(simulated decay) - f(the same model nudged from its equilibrium)     [Hz]
///   zeta_shift = zeta(simulated decay) - zeta(nudged)                                   [1]
/// (the nudged decay, 1e-5 of the length, is linear; subtracting it rather than the eigenvalue
/// removes what the integrator's own period error and dissipation add to both),
/// each multiplied by `scale` = (A_measured / A_simulated)^2 (a backbone curve is even in the
/// amplitude A: its first term is quadratic) when the experiment's release and the measured record
/// do not start at the same amplitude.
struct AmplitudeShift {
  double f_shift_hz = 0.0;
  double zeta_shift = 0.0;
  double linear_f_hz = 0.0, simulated_f_hz = 0.0;
  double linear_zeta = 0.0, simulated_zeta = 0.0;  ///< linear: alpha / (2 omega_1) of the eigenproblem
  double small_f_hz = 0.0, small_zeta = 0.0;         ///< of the nudged (linear) decay
  double measured_amplitude = 0.0, simulated_amplitude = 0.0;
  double scale = 1.0;
  std::string description;  ///< what was simulated, in one sentence
};

/// The beam experiment with Young's modulus `youngs_modulus_pa` and mass-proportional damping
/// alpha = 2 sigma of the measured mode (beta = 0; so the model decays as the record does),
/// released by its initial condition and simulated for `duration_s` (at most 60 periods of the
/// linear f1: later, smaller cycles shift less, so for a longer record the shift's size is
/// overstated, never understated); its marker coordinate `axis`
/// (0: x, 1: y) sampled at `sample_rate_hz` and identified with `options`; the simulated mode
/// nearest the linear f1 is compared with the nudged one's. Throws std::invalid_argument for a bad
/// axis, duration or rate, or when the simulated record has no mode; ancf::SimulationError from the
/// model.
AmplitudeShift amplitude_shift(const ancf::BeamExperiment& experiment, double youngs_modulus_pa,
                               const FittedMode& measured, double duration_s, double sample_rate_hz, int axis,
                               const IdentifyOptions& options = {});

}  // namespace flexid::identify
