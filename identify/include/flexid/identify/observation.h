// The measurement model of a fit: how a simulated marker position is seen in a measured frame.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexid/identify/measured_path.h"
#include "flexid/identify/tolerances.h"

namespace flexid::identify {

/// Maps a world point p [m] (interface.md's frame; the beam's has z = 0) to the coordinates a track
/// measured of it, so that the fit's residual of frame k is
///   r_k = metres_per_unit() (predict(p_sim(t_k)) - measured(track, k))   [m],
/// over the first dimensions() coordinates. World coordinates measure p itself; a perspective camera
/// measures its pixel (apps/ adapts the tracker's camera model to this interface).
class Observation {
 public:
  virtual ~Observation() = default;
  /// "world" or "camera": FIT.json's `observation`.
  virtual std::string name() const = 0;
  /// Coordinates compared per frame (2 or 3).
  virtual int dimensions() const = 0;
  /// Throws std::invalid_argument naming what is missing when the track lacks the coordinates read.
  virtual void check(const MeasuredPath& track) const = 0;
  /// The measured coordinates of frame k (the first dimensions() entries are used).
  virtual Eigen::Vector3d measured(const MeasuredPath& track, size_t k) const = 0;
  /// The prediction for world point p and, when jacobian is not null, its derivative with respect to
  /// p (rows beyond dimensions() are not read).
  virtual Eigen::Vector3d predict(const Eigen::Vector3d& p_m, Eigen::Matrix3d* jacobian) const = 0;
  /// Metres per unit of the measured coordinates: 1 for world coordinates, the metres per pixel at the
  /// target's distance for a camera. Only the residuals' unit changes with it, not the estimates.
  virtual double metres_per_unit() const { return 1.0; }
  /// The observation's own inputs, their standard uncertainties resolved from `tolerances` (type B
  /// inputs of the fit's budget: a camera's intrinsics and pose, camera_input_tolerances()). None
  /// for world coordinates: their calibration is an input of the measured coordinates instead
  /// (measurement_input_tolerances()).
  virtual std::vector<InputTolerance> inputs(const SpecTolerances& tolerances) const;
  /// predict() (without the Jacobian) with input `name` of inputs() moved by delta, in its unit.
  /// Throws std::invalid_argument for a name inputs() does not list.
  virtual Eigen::Vector3d predict_moved(const Eigen::Vector3d& p_m, const std::string& name, double delta) const;
};

/// The world coordinates x, y (dimensions 2) or x, y, z (dimensions 3) as measured.
std::unique_ptr<Observation> world_observation(int dimensions);

}  // namespace flexid::identify
