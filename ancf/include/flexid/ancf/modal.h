// Small oscillations about an equilibrium: the linearised structure's natural frequencies and modes.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/parameters.h"

namespace flexid::ancf {

struct Mode {
  double omega_rad_s = 0.0;  ///< undamped natural circular frequency
  double f_hz = 0.0;
  double zeta = 0.0;         ///< Rayleigh damping ratio alpha / (2 omega) + beta omega / 2
  Eigen::VectorXd shape;     ///< mass-normalised mode shape (phi^T M phi = 1)
};

/// The `count` lowest modes of M(q) dq'' + K_t(q) dq = 0 about the equilibrium q of any structure
/// model (structure.h), K_t the tangent stiffness (elastic minus the tip body's gravity stiffness, so
/// a sagging structure's geometric stiffening is in it), sorted by frequency: a dense generalized
/// symmetric eigenproblem (fine up to ~1000 coordinates: 0.1 s at the 8 x 4 plate's 480). The damping
/// ratio is exact for alpha; for beta up to the tip body's gravity stiffness, which K_t has and the
/// damping does not. Throws SimulationError when the equilibrium is not stable.
template <class Model>
std::vector<Mode> linearized_modes(const Model& model, const Eigen::VectorXd& q, const Parameters<double>& p,
                                   int count);

}  // namespace flexid::ancf
