// What a fit found: the unknowns with their uncertainty, the residuals, how the solver ended.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexid/identify/uncertainty.h"
#include "flexid/identify/warning.h"

namespace flexid::identify {

/// One unknown of the fit (fit_unknowns.h), in SI units.
struct FitParameter {
  std::string name;     ///< e.g. "youngs_modulus_pa"
  double start = 0.0;   ///< the value given (experiment / options)
  double initial = 0.0; ///< after the starting-value estimates, where the least squares began
  double value = 0.0;
  double std = 0.0;     ///< the total standard uncertainty (the budget's root-sum-square); NaN if unknown
};

struct FitSummary {
  std::vector<FitParameter> parameters;  ///< the unknowns in fit_unknowns.h's order
  Eigen::MatrixXd covariance;            ///< of the unknowns in their SI units, every component of the
                                         ///< budget (NaN when not available)
  /// The budget behind the std: statistical (robust), discretisation, each input (uncertainty.h).
  /// Empty when FitOptions::uncertainty.enabled is false; then std is the white-noise standard error.
  UncertaintyBudget uncertainty;

  // The interface's keys, for convenience (also in `parameters`).
  double youngs_modulus_pa = 0.0, youngs_modulus_std_pa = 0.0;
  double alpha_per_s = 0.0, alpha_std_per_s = 0.0;
  double time_shift_s = 0.0;  ///< the fitted t0, or the fixed one
  double correlation_e_alpha = 0.0;

  double rms_residual_m = 0.0;     ///< sqrt(sum r^2 / number of residuals) [m] (observation.h)
  double residual_std_m = 0.0;     ///< sqrt(sum r^2 / (residuals - unknowns)), scales the covariance
  int residuals = 0;
  int iterations = 0;              ///< Ceres's successful + unsuccessful steps
  bool converged = false;          ///< Ceres converged and the covariance is of full rank
  std::string termination;         ///< Ceres's termination type and message
  /// Doubts about the result: untrusted ones (not converged, rank-deficient, an unknown not
  /// determined or at a bound, an implausible E) and caveats (a starting estimate that fell back,
  /// amplitude-dependent damping); `concerns` names the FIT.json key.
  std::vector<Warning> warnings;
  double reciprocal_condition = 0.0;  ///< of the column-scaled J^T J at the solution
  int double_simulations = 0, jet_simulations = 0, failed_simulations = 0;
  double seconds_estimates = 0.0, seconds_least_squares = 0.0, seconds_total = 0.0;
  std::vector<std::string> estimate_log;  ///< what the starting-value estimates did

  std::string model;               ///< "beam" or "plate"
  std::string observation;         ///< "world" or "camera"
  int dimensions = 2;              ///< coordinates compared per frame
  /// The fitted marker at the measured times in the world frame, the calibration correction applied
  /// (z_fit_m for a plate only), and what the observation predicts of it (the measured coordinates'
  /// fitted values: x, y (, z) for a world fit, u, v for a camera fit).
  std::vector<double> x_fit_m, y_fit_m, z_fit_m;
  std::vector<Eigen::Vector3d> predicted;

  const FitParameter* find(const std::string& name) const;
  /// No untrusted warning.
  bool trusted() const { return identify::trusted(warnings); }
  /// A few lines: the unknowns with start, fitted value and std, residual, iterations, time.
  std::string brief_report() const;
};

}  // namespace flexid::identify
