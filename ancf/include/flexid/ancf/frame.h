// A point of a structure with its orthonormal frame, in the world frame of interface.md.
#pragma once

#include <Eigen/Core>

namespace flexid::ancf {

/// The tip frame of interface.md at a point: t along the structure towards its free end, n its
/// normal (t rotated +90 deg in the beam's plane; the plate's surface normal, +y when it lies flat),
/// w = t x n (+z: out of the beam's plane; across the plate's width). Positions in metres.
struct Frame {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::UnitX();
  Eigen::Vector3d n = Eigen::Vector3d::UnitY();
  Eigen::Vector3d w = Eigen::Vector3d::UnitZ();
  /// origin + a t + b n + c w for local coordinates (a, b, c) [m].
  Eigen::Vector3d point(const Eigen::Vector3d& local_m) const {
    return origin_m + local_m[0] * t + local_m[1] * n + local_m[2] * w;
  }
};

}  // namespace flexid::ancf
