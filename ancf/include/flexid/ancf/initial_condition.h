// How an experiment starts at t = 0 (interface.md's `initial:`), one meaning for beam and plate.
#pragma once

#include <Eigen/Core>

namespace flexid::ancf {

/// The shapes of interface.md's `initial:`.
enum class InitialShape {
  kStraight,        ///< undeformed (straight, flat), at rest, released at t = 0 (gravity then bends it)
  kStaticTipForce,  ///< the equilibrium under gravity and tip_force_n on the tip, at rest, released
  kTipVelocity,     ///< the gravity equilibrium, the tip set moving at tip_velocity_m_s by a short
                    ///< impulse lasting one time step (impact.h): a hammer blow
};

/// The start of a structure with D world coordinates (2: the planar beam; 3: the plate). Forces and
/// velocities act on the tip: the tip body's attachment point (the beam's free end node; a point of
/// the plate's free edge), or the marker's attachment when there is no tip body.
template <int D>
struct InitialCondition {
  using Vector = Eigen::Matrix<double, D, 1>;
  InitialShape shape = InitialShape::kStraight;
  Vector tip_force_n = Vector::Zero();       ///< [N]
  Vector tip_velocity_m_s = Vector::Zero();  ///< [m/s]
};

}  // namespace flexid::ancf
