// The least-squares problem of one fit: the experiment simulated at the unknowns, sampled at the
// track's times, corrected by the calibration unknowns and seen through the observation. The
// structure enters only through simulate(); everything else is written once. Internal to identify.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit_layout.h"
#include "flexid/ancf/experiments.h"
#include "flexid/identify/fit_options.h"
#include "flexid/identify/measured_path.h"
#include "flexid/identify/observation.h"

namespace flexid::identify::detail {

/// The simulated marker at one time, embedded in 3D (the beam's z = 0): column 0 the position [m],
/// column 1 + k its derivative with respect to the internal unknown of Jet slot k, and the velocity.
struct PathSample {
  Eigen::Matrix<double, 3, 1 + kMaxSlots> parts = Eigen::Matrix<double, 3, 1 + kMaxSlots>::Zero();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
};

/// A simulated marker path, sampled by cubic Hermite interpolation on the simulator's output steps
/// (before t = 0 the marker rests at its start).
class PathSampler {
 public:
  virtual ~PathSampler() = default;
  virtual PathSample at(double t_s) const = 0;
};

/// True on a thread that runs one of several simulations at once (the budget's parallel work): a
/// fit model's Jet runs then take no derivative thread of their own (ancf's derivative_thread).
bool& in_parallel_work();

class FitModel {
 public:
  /// step_s: the simulation's output step [s]; nominal: the parameters that are not fitted.
  FitModel(const MeasuredPath& track, const FitOptions& options, const Layout& layout, const Observation& observation,
           const ancf::Parameters<double>& nominal, double step_s);
  virtual ~FitModel() = default;

  const Layout& layout() const { return L_; }
  const MeasuredPath& track() const { return track_; }
  const Observation& observation() const { return obs_; }
  int dimensions() const { return d_; }
  int num_residuals() const { return d_ * static_cast<int>(track_.size()); }
  double time_shift(const double* x) const;

  /// Residuals (and the row-major Jacobian when J is not null); a cache holds the last point. With
  /// values_only a trial point is simulated in double even when derivatives_on_trial_steps is set.
  /// Throws what the simulation throws.
  void evaluate(const double* x, double* r, double* J, bool values_only = false);
  /// evaluate() that counts and records a failure instead of throwing (for Ceres).
  bool try_evaluate(const double* x, double* r, double* J);
  /// The world marker (the calibration correction applied) and its prediction by the observation at
  /// the track's times, from one double simulation at x.
  void fitted(const double* x, std::vector<Eigen::Vector3d>* world, std::vector<Eigen::Vector3d>* predicted);
  /// A double simulation at x to duration_s [s], for the lag search: the predicted coordinate c at t.
  std::unique_ptr<PathSampler> simulate_double(const double* x, double duration_s);
  Eigen::Vector3d predict(const PathSample& s, const double* x) const;
  /// d(residual)/dt of every residual at x: how the residuals move when every sample's time moves
  /// forward by 1 s (metres_per_unit() times the observation's derivative of the corrected velocity).
  std::vector<double> residual_rates(const double* x);

  int double_simulations = 0, jet_simulations = 0, failed_simulations = 0;
  std::string first_failure;

 protected:
  /// The experiment simulated at the internal unknowns x (jet: with derivatives) to duration_s.
  virtual std::unique_ptr<PathSampler> simulate(const double* x, bool jet, double duration_s) = 0;
  const FitOptions& options() const { return opt_; }
  const ancf::Parameters<double>& nominal() const { return nominal_; }

 private:
  double default_duration(const double* x) const;
  void residuals(const PathSampler& path, const double* x, double* r, double* J) const;

  const MeasuredPath& track_;
  FitOptions opt_;
  Layout L_;
  const Observation& obs_;
  int d_;
  ancf::Parameters<double> nominal_;
  double step_s_;
  std::vector<double> cache_x_, cache_r_, cache_J_;
  bool cache_has_J_ = false;
  std::unique_ptr<PathSampler> cache_path_;  // the simulation behind the cached residuals
};

/// The FitModel of an experiment on a structure model (instantiated for the beam and the plate).
template <class Model>
std::unique_ptr<FitModel> make_fit_model(const ancf::Experiment<Model>& experiment, const MeasuredPath& track,
                                         const FitOptions& options, const Layout& layout,
                                         const Observation& observation);

}  // namespace flexid::identify::detail
