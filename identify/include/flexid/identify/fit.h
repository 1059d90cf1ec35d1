// The fit: Young's modulus and Rayleigh damping (and optionally a time shift, a calibration
// correction, beta and the tip mass) by least squares between a simulated and a measured marker path:
// of the beam (planar, x and y) or of the plate (x, y and, when the track has it, z).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/experiment.h"
#include "flexid/ancf/plate_experiment.h"

namespace flexid::identify {

/// A measured marker path: the valid frames only (quality > 0), times increasing [s], world
/// coordinates of interface.md [m]. z_m empty: a 2D track (x, y only); otherwise one z per sample
/// (a plate's track from a 3D source; the beam moves in the x-y plane and takes no z).
struct MeasuredPath {
  std::vector<double> t_s;
  std::vector<double> x_m;
  std::vector<double> y_m;
  std::vector<double> z_m;
  size_t size() const { return t_s.size(); }
};

/// What the fit varies and how. Ceres-style: fill in, then validate() (fit_cantilever() calls it).
///
/// Unknowns, in this order in FitSummary::names / covariance:
///   youngs_modulus_pa   always       as the factor s = E / E_start (the model's E): well scaled
///   alpha_per_s         always       bound >= 0
///   beta_s              fit_beta     bound >= 0 (internally in ms)
///   time_shift_s        fit_time_shift: t0, the simulated time of frame time 0 (the camera started
///                       t0 after the release; before the release the marker rests at its start)
///   rotation_rad, offset_x_m, offset_y_m   fit_calibration: the simulated point is compared as
///                       R(rotation) p_sim + offset with the measured one (a small calibration error);
///                       for the plate R turns about world z and the offset is in x, y (z unchanged)
///   tip_mass_kg         fit_tip_mass (needs a tip body), as a factor on the experiment's mass
struct FitOptions {
  bool fit_beta = false;
  bool fit_time_shift = false;
  bool fit_calibration = false;
  bool fit_tip_mass = false;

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
  /// The fit counts as rank-deficient (converged false) when the reciprocal condition number of
  /// J^T J, columns scaled to unit norm, is below this.
  double min_reciprocal_condition = 1.0e-12;
  /// ... or when an unknown is not determined by the track: E (and the tip mass) with a std above
  /// max_relative_std of its value; alpha with a std above max(max_relative_std |alpha|,
  /// alpha_std_floor_per_s) (the floor keeps a well-determined alpha near 0 from being flagged).
  double max_relative_std = 0.5;
  double alpha_std_floor_per_s = 0.01;
  /// Evaluate trial steps with derivatives too (one Jet simulation per trial instead of a double
  /// one plus a Jet one when the step is accepted): faster when few steps are rejected.
  bool derivatives_on_trial_steps = true;
  bool verbose = false;  ///< Ceres's per-iteration log on stdout

  /// Throws std::invalid_argument naming the first bad option.
  void validate() const;
};

/// One unknown of the fit.
struct FitParameter {
  std::string name;     ///< e.g. "youngs_modulus_pa"
  double start = 0.0;   ///< the value given (experiment / options)
  double initial = 0.0; ///< after the starting-value estimates, where the least squares began
  double value = 0.0;
  double std = 0.0;     ///< standard deviation (covariance scaled by the residual variance); NaN if unknown
};

struct FitSummary {
  std::vector<FitParameter> parameters;  ///< the unknowns in FitOptions' order
  Eigen::MatrixXd covariance;            ///< of the unknowns in their SI units (NaN when not available)

  // The interface's keys, for convenience (also in `parameters`).
  double youngs_modulus_pa = 0.0, youngs_modulus_std_pa = 0.0;
  double alpha_per_s = 0.0, alpha_std_per_s = 0.0;
  double time_shift_s = 0.0;  ///< the fitted t0, or the fixed one
  double correlation_e_alpha = 0.0;

  double rms_residual_m = 0.0;     ///< sqrt(sum r^2 / number of residuals), r = simulated - measured
  double residual_std_m = 0.0;     ///< sqrt(sum r^2 / (residuals - unknowns)), scales the covariance
  int residuals = 0;
  int iterations = 0;              ///< Ceres's successful + unsuccessful steps
  bool converged = false;          ///< Ceres converged and the covariance is of full rank
  std::string termination;         ///< Ceres's termination type and message
  std::string warning;             ///< one line when not converged or rank-deficient; else empty
  double reciprocal_condition = 0.0;  ///< of the column-scaled J^T J at the solution
  int double_simulations = 0, jet_simulations = 0, failed_simulations = 0;
  double seconds_estimates = 0.0, seconds_least_squares = 0.0, seconds_total = 0.0;
  std::vector<std::string> estimate_log;  ///< what the starting-value estimates did

  /// The fitted path at the measured times (in the measured frame: rotation and offset applied);
  /// z_fit_m only for a track with z_m.
  std::vector<double> x_fit_m, y_fit_m, z_fit_m;
  int dimensions = 2;              ///< coordinates compared per frame: 2 (x, y) or 3 (x, y, z)

  const FitParameter* find(const std::string& name) const;
  /// A few lines: the unknowns with start, fitted value and std, residual, iterations, time.
  std::string brief_report() const;
};

/// Thrown when the fit cannot be carried out: the simulation fails at the start or the solver
/// cannot evaluate the problem. The message says why.
class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Fits the experiment's simulation to the measured path. The experiment gives the starting E
/// (beam.youngs_modulus_pa), the starting / fixed damping and everything that is not fitted; its
/// simulation duration is replaced by the track's. Throws std::invalid_argument for bad options or
/// a track with fewer samples than unknowns, FitError when the simulation cannot be run.
FitSummary fit_cantilever(const ancf::CantileverExperiment& experiment, const MeasuredPath& track,
                          const FitOptions& options = {});

/// Fits a plate experiment's simulation (ancf::simulate_plate_marker) to the measured path: x, y and,
/// when track.z_m is not empty, z at every frame. The experiment gives the starting E (the plate's
/// material E11_pa; the fit scales E11, E22 and E12 together: Parameters::stiffness_factor), the
/// starting / fixed damping (plate.damping) and the tip body (plate.tip_body). Everything else as
/// fit_cantilever; the reported youngs_modulus_pa is E11.
FitSummary fit_plate(const ancf::PlateExperiment& experiment, const MeasuredPath& track,
                     const FitOptions& options = {});

/// The names of the unknowns for these options, in their order (FitSummary::parameters).
std::vector<std::string> fit_unknown_names(const FitOptions& options);

/// The fit's residuals at the unknowns u (SI units, fit_unknown_names' order): r has 2 entries per
/// sample, x then y, the (calibration-corrected) simulated marker minus the measured one [m]. With
/// J not null also dr/du from one Jet simulation; with J null one double simulation. For tests
/// and diagnostics; throws what the simulation throws.
void fit_residuals(const ancf::CantileverExperiment& experiment, const MeasuredPath& track, const FitOptions& options,
                   const Eigen::VectorXd& unknowns, Eigen::VectorXd* r, Eigen::MatrixXd* J = nullptr);

/// fit_residuals of the plate: 3 entries per sample (x, y, z) when track.z_m is given, else 2.
void fit_residuals(const ancf::PlateExperiment& experiment, const MeasuredPath& track, const FitOptions& options,
                   const Eigen::VectorXd& unknowns, Eigen::VectorXd* r, Eigen::MatrixXd* J = nullptr);

/// The mean oscillation period [s] of a sampled signal from its upward crossings of the mean (with
/// hysteresis of 10 % of the standard deviation, linearly interpolated); 0 when fewer than two.
double mean_crossing_period(const std::vector<double>& t_s, const std::vector<double>& value);

}  // namespace flexid::identify
