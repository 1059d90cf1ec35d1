// The velocity field of a short impact on the tip of a structure at rest.
#pragma once

#include <Eigen/Core>

#include "flexid/ancf/parameters.h"

namespace flexid::ancf {

/// The velocities v0 [m/s, 1/s] right after an impact on the tip lasting about one time step h [s],
/// for a structure at rest at q (any model of structure.h):
///   v0 = A^-1 M A^-1 G lambda,  A = M(q) + h^2 K_t(q),
/// with G = tip_force_directions() and the impulse lambda [N s] chosen so that the tip moves at
/// tip_velocity_m_s (G^T v0 = tip_velocity). Mode k with frequency omega_k gets the impulse response
/// of an instantaneous blow times 1 / (1 + (omega_k h)^2)^2: the modes the step resolves are struck as
/// by a hammer, the unresolved ones (element-level and membrane modes, omega ~ 1e4-1e5 rad/s) barely,
/// which is what an impact of finite duration does. (Giving the velocity to the tip's nodes alone
/// instead excites those modes so hard that Newton fails within a few 1 ms steps.) Double precision.
/// Throws SimulationError when A is singular.
template <class Model>
Eigen::VectorXd impact_velocity(const Model& model, const Eigen::VectorXd& q, const Parameters<double>& p,
                                const Eigen::Matrix<double, Model::kDim, 1>& tip_velocity_m_s, double step_s);

}  // namespace flexid::ancf
