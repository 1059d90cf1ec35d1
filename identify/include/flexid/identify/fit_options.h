// What a fit varies and how: Ceres-style options that validate themselves.
#pragma once

#include "flexid/identify/tolerances.h"

namespace flexid::identify {

/// Fill in, then validate() (the fit calls it). The unknowns and their order are fit_unknowns.h's
/// table: E and alpha always, the others when their flag here is set.
struct FitOptions {
  bool fit_beta = false;         ///< beta_s, Rayleigh's stiffness-proportional coefficient
  bool fit_time_shift = false;   ///< time_shift_s: t0, the simulated time of frame time 0
  bool fit_calibration = false;  ///< rotation_rad, offset_x_m, offset_y_m: a small error of the world frame
  bool fit_tip_mass = false;     ///< tip_mass_kg (needs a tip body)

  /// Starting t0 [s]; with fit_time_shift and estimate_time_shift it is searched first by a
  /// least-squares lag search ("cross-correlation") over [-max_time_shift_s, max_time_shift_s].
  double initial_time_shift_s = 0.0;
  bool estimate_time_shift = true;
  double max_time_shift_s = 0.5;
  /// Before the least squares: match the oscillation period of simulation and track by scaling E
  /// (a few double simulations), which puts a start 20 % off in E inside the basin of convergence.
  bool estimate_youngs_modulus = true;
  /// Before the least squares: alpha from the decay of the cycle amplitudes (track against simulation).
  bool estimate_alpha = true;

  enum class Loss { kSquared, kHuber, kCauchy };
  Loss loss = Loss::kSquared;
  double loss_scale_m = 1.0e-3;  ///< the residual size where a robust loss starts to bend

  /// Continuation in time: a track longer than 1.5 windows is fitted first on its first
  /// continuation_window_s, then on windows twice as long, each stage starting where the last one
  /// ended, and last on the whole track. A long oscillating record has many local minima in E (a
  /// phase lag of whole periods); a short one has one. 0 fits the whole track at once.
  double continuation_window_s = 3.0;

  int max_iterations = 50;
  double function_tolerance = 1.0e-8;
  double gradient_tolerance = 1.0e-12;
  double parameter_tolerance = 1.0e-8;
  /// The least squares has converged when a successful step moved every unknown by less than this
  /// fraction of its statistical standard deviation (s^2 (J^T J)^-1 at the new point, s^2 the
  /// residuals' mean square) and the Gauss-Newton step left, (J^T J)^-1 J^T r, is below one: what is
  /// left to gain is far below what the track can tell. A simulated cost is smooth only down to the
  /// simulation's Newton tolerance, a few tenths of that std on a long, clean track; there Ceres's
  /// own tolerances keep it taking steps of about 1e-7 relative. 0: Ceres's tolerances alone.
  double step_tolerance_of_std = 1.0e-2;
  /// The fit counts as rank-deficient (converged false) when the reciprocal condition number of
  /// J^T J, columns scaled to unit norm, is below this.
  double min_reciprocal_condition = 1.0e-12;
  /// ... or when an unknown is not determined by the track: E (and the tip mass) with a std above
  /// max_relative_std of its value; alpha with a std above max(max_relative_std |alpha|,
  /// alpha_std_floor_per_s) (the floor keeps a well-determined alpha near 0 from being flagged).
  double max_relative_std = 0.5;
  double alpha_std_floor_per_s = 0.01;
  /// A fit that leaves more than this share of the measured motion's variance in its residuals, or
  /// whose alpha damps mode 1 beyond this damping ratio, is not trusted (fit_summary.h warnings).
  double max_unexplained_share = 0.5;
  double max_damping_ratio = 0.3;
  /// Evaluate trial steps with derivatives too (one Jet simulation per trial instead of a double
  /// one plus a Jet one when the step is accepted): faster when few steps are rejected. The fit's
  /// unknowns have bounds, and Ceres's projected line search on a bounded problem asks for the
  /// gradient at every trial point, so false saves nothing while that search runs (docs/fit.md).
  bool derivatives_on_trial_steps = true;
  bool verbose = false;  ///< Ceres's per-iteration log on stdout

  /// The uncertainty budget after the fit (FitSummary::uncertainty; docs/uncertainty.md).
  struct Uncertainty {
    bool enabled = true;
    /// The discretisation component: the residuals re-evaluated on a mesh twice as fine (the plate's
    /// twice in each direction) at the solution. Costs one simulation of that mesh.
    bool refine_mesh = true;
    /// The time-step component: the residuals re-evaluated with half the simulation step (fixed
    /// steps, as the fit's) at the solution. Costs one simulation at twice the steps.
    bool refine_step = true;
    /// The structure's inputs (length, section, density, tip body): two simulations each, then the
    /// refits below; false leaves them out of the budget (and lists them as not included): the
    /// measurement's inputs and the statistical part need no simulation.
    bool structure_inputs = true;
    /// The structure inputs' components are refits: from the solution moved by the linearised shift,
    /// the least squares on the experiment with the input at +-1 standard uncertainty, stopped when the
    /// Gauss-Newton step left is below this fraction of every unknown's linearised total, that step
    /// then taken (each side costs one Jet simulation besides the double one; more where the shift is
    /// nonlinear, as on a large release with the model off the data). 0: the linearised shift alone.
    /// On a track the fit takes in continuation stages, the refits follow the same windows.
    double refit_tolerance = 0.05;
    int refit_max_iterations = 10;  ///< per side and window; stopped by it: a refit_not_converged warning
    SpecTolerances tolerances;  ///< the type B inputs (not given: the defaults of tolerances.h)
    int bandwidth = -1;         ///< the robust covariance's lag window [samples]; < 0: chosen from the data
  } uncertainty;

  /// Throws std::invalid_argument naming the first bad option.
  void validate() const;
};

}  // namespace flexid::identify
