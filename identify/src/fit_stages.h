// The fit's named stages (fit.h): input checks, starting-value estimates, the least squares, the
// covariance and the summary. Each works on a FitModel, so it is written once for every structure
// and observation. Internal to identify.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "fit_model.h"
#include "flexid/identify/fit_summary.h"

namespace flexid::identify::detail {

/// Stage 1: what the fit needs of its inputs (the options valid, a finite track with increasing times
/// and more residuals than unknowns, z only for a structure that moves in 3D, a tip body for the tip
/// mass). Throws std::invalid_argument naming the first problem.
void check_fit_inputs(const MeasuredPath& track, const FitOptions& options, const Observation& observation,
                      const Layout& layout, int structure_dimensions, bool has_tip_body, const std::string& structure);

/// The track's samples with t <= t_end (every coordinate it has).
MeasuredPath samples_until(const MeasuredPath& track, double t_end);

/// The continuation's windows before the whole track (FitOptions::continuation_window_s): w, 2w,
/// 4w, ... each shorter than the track's span / 1.5; none when w is 0 or the span is at most 1.5 w.
std::vector<double> continuation_windows(const MeasuredPath& track, double window_s);

/// Every unknown's bounds (fit_unknowns.h) in internal units, in the layout's order (+-inf: none).
void unknown_bounds(const Layout& layout, const FitOptions& options, Eigen::VectorXd* lower, Eigen::VectorXd* upper);

/// Which part of the track the estimates run on, and the coordinate they follow.
struct EstimationWindow {
  int coordinate = 1;           ///< the measured coordinate that moves most (by variance)
  double period_s = 0.0;        ///< the whole track's mean crossing period (0: none)
  double head_end_s = 0.0;      ///< the estimates use the samples up to here (4.5 periods, or all)
  bool on_head = false;         ///< true when that is less than the whole track
  std::string note;             ///< why the whole track is used although it is long (else empty)
};
EstimationWindow estimation_window(const MeasuredPath& track, const Observation& observation);

/// Stage 2: the starting values (fit_estimates.h) on `head`, the fit model of the window's samples:
/// a start that cannot be simulated is made stiffer (E factor 1.25^k); then the period match for E,
/// the lag search for t0 (with the period matched again when t0 moved), the decay for alpha. Updates
/// x (internal units) and logs every step. Throws FitError when no start can be simulated.
void estimate_starting_values(FitModel& head, const FitOptions& options, const EstimationWindow& window,
                              double step_s, std::vector<double>* x, std::vector<std::string>* log,
                              std::vector<Warning>* warnings);

/// Stage 3: the least squares. Ceres (dense QR, trust region) on one residual block of all the
/// frames, with the table's bounds (fit_unknowns.h) and the options' loss.
class LeastSquares {
 public:
  LeastSquares(FitModel& model, const FitOptions& options, std::vector<double>* x);
  /// Solves from *x; throws FitError when Ceres fails (the simulation could not be evaluated).
  void solve();
  /// The uncertainty budget's warm-started refit: solves from *x until the Gauss-Newton step left at
  /// the current point, (J^T J)^-1 J^T r, is below `tolerance` (internal units) in every unknown,
  /// checked from the start point on, for at most max_iterations; then takes that step. True when
  /// it stopped so or Ceres's own tolerances ended it; throws FitError as solve().
  bool solve_until_step_below(const Eigen::VectorXd& tolerance, int max_iterations);
  const ceres::Solver::Summary& summary() const { return ceres_summary_; }
  /// (J^T J)^-1 at *x by ceres::Covariance (dense SVD), in internal units; false when rank-deficient.
  bool unscaled_covariance(Eigen::MatrixXd* c);

 private:
  void throw_on_failure() const;
  FitModel& model_;
  const FitOptions& options_;
  std::vector<double>& x_;
  ceres::Problem problem_;
  ceres::Solver::Summary ceres_summary_;
};

/// A caveat on alpha (fit_caveats.cc) when identify finds amplitude-dependent damping in the
/// measured coordinate that moves most: Rayleigh damping cannot represent it.
void add_damping_caveat(const MeasuredPath& track, const Observation& observation, FitSummary* summary);

/// Untrusted warnings when the fitted motion is not the measured one: residuals that leave more
/// than options.max_unexplained_share of the measured variance, or an alpha whose damping ratio at
/// the track's period (estimation_window) exceeds options.max_damping_ratio (fit_plausibility.cc).
void warn_implausible_motion(FitModel& model, const std::vector<double>& residuals, const FitOptions& options,
                             FitSummary* summary);

/// Stage 4 and the summary: residuals, Jacobian and rank at the solution, the covariance scaled by the
/// residual variance, the unknowns in SI (units: internal_units()), the checks that make a fit
/// "converged", and the fitted path.
void summarise_solution(FitModel& model, LeastSquares& solver, const FitOptions& options, const std::vector<double>& x,
                        const std::vector<double>& x_start, const std::vector<double>& x_initial,
                        const Eigen::VectorXd& unit, FitSummary* summary);

/// Stage 5: the uncertainty budget at the solution x (internal units; SI = x * unit):
/// fit_uncertainty.cc. Puts it in summary->uncertainty and the totals in the parameters' std, the
/// covariance and the E / alpha std. Does nothing when options.uncertainty.enabled is false or the
/// covariance is not available (a rank-deficient fit keeps its NaN).
template <class Model>
void add_uncertainty_budget(const ancf::Experiment<Model>& experiment, const FitOptions& options, FitModel& model,
                            const std::vector<double>& x, const Eigen::VectorXd& unit, FitSummary* summary);

std::string format_number(double v);
/// "CONVERGENCE: <Ceres's message>".
std::string termination_text(const ceres::Solver::Summary& summary);

}  // namespace flexid::identify::detail
