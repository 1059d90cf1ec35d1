// The fit: Young's modulus and Rayleigh damping (and optionally beta, a time shift, a calibration
// correction and the tip mass) by least squares between the simulated and the measured marker path,
// for any structure (the beam, the plate) and any measurement model (world coordinates, a camera).
#pragma once

#include <stdexcept>

#include <Eigen/Core>

#include "flexid/ancf/experiments.h"
#include "flexid/identify/fit_options.h"
#include "flexid/identify/fit_summary.h"
#include "flexid/identify/fit_unknowns.h"
#include "flexid/identify/measured_path.h"
#include "flexid/identify/observation.h"

namespace flexid::identify {

/// Thrown when the fit cannot be carried out: the simulation fails at the start or the solver
/// cannot evaluate the problem. The message says why.
class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Fits the experiment's simulation to the measured path. The experiment gives the starting E
/// (Spec::reference_youngs_modulus_pa; for the plate E11, with E22 and E12 scaled alike), the
/// starting / fixed damping and everything that is not fitted; its simulation duration is replaced by
/// the track's. `observation` null: the world coordinates x, y (and z when the track has z_m). The
/// stages (fit_stages.h): input checks, starting-value estimates, Ceres, covariance, and the
/// continuation in time (FitOptions::continuation_window_s). Throws std::invalid_argument for bad
/// options or a track that cannot be fitted, FitError when the simulation cannot be run.
template <class Model>
FitSummary fit(const ancf::Experiment<Model>& experiment, const MeasuredPath& track, const FitOptions& options = {},
               const Observation* observation = nullptr);
/// The same for a beam or plate experiment read from experiment.yaml.
FitSummary fit(const ancf::AnyExperiment& experiment, const MeasuredPath& track, const FitOptions& options = {},
               const Observation* observation = nullptr);

/// The fit's residuals at the unknowns u (SI units, fit_unknown_names' order): dimensions() entries
/// per sample (observation.h) [m]. With J not null also dr/du from one Jet simulation; with J null
/// one double simulation. For tests and diagnostics; throws what the simulation throws.
template <class Model>
void fit_residuals(const ancf::Experiment<Model>& experiment, const MeasuredPath& track, const FitOptions& options,
                   const Eigen::VectorXd& unknowns, Eigen::VectorXd* r, Eigen::MatrixXd* J = nullptr,
                   const Observation* observation = nullptr);

}  // namespace flexid::identify
