// The uncertainty budget (uncertainty.h) of a mode's natural frequency and damping ratio from a
// free decay: statistical, the frame rate, and the amplitude's shift from the linear values.
#pragma once

#include "flexid/identify/amplitude_shift.h"
#include "flexid/identify/damped_sinusoids.h"
#include "flexid/identify/tolerances.h"
#include "flexid/identify/uncertainty.h"

namespace flexid::identify {

/// Parameters "f_hz" [Hz] and "zeta" [1] of `mode`, components:
/// - statistical (A): the Newey-West standard errors of the damped-sinusoid fit (f_std_robust_hz,
///   zeta_std_robust), the white-noise ones kept as white_noise_std;
/// - frame_rate (B): a relative error e of the frames per second scales every time, so f by
///   (1 + e) and zeta (a ratio of two rates) not at all: f e_std;
/// - amplitude (model), when `shift` is given: -f_shift, -zeta_shift, the way to the linear
///   (small-vibration) values that a natural frequency and a modal damping ratio are.
/// `tolerances` gives the frame rate's (its default when not given).
UncertaintyBudget mode_budget(const FittedMode& mode, const SpecTolerances& tolerances,
                              const AmplitudeShift* shift = nullptr);

}  // namespace flexid::identify
