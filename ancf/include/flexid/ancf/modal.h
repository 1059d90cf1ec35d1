// Small oscillations about an equilibrium: the linearised model's natural frequencies and modes.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/ancf/parameters.h"

namespace flexid::ancf {

struct Mode {
  double omega_rad_s = 0.0;  ///< undamped natural circular frequency
  double f_hz = 0.0;
  double zeta = 0.0;         ///< Rayleigh damping ratio alpha / (2 omega) + beta omega / 2
  Eigen::VectorXd shape;     ///< mass-normalised mode shape (phi^T M phi = 1)
};

/// The `count` lowest modes of M(q) dq'' + K_t(q) dq = 0 about the equilibrium q, with K_t the
/// tangent stiffness (elastic minus the tip body's gravity stiffness, so a sagging beam's geometric
/// stiffening is in it), sorted by frequency.
std::vector<Mode> linearized_modes(const CantileverModel& model, const Eigen::VectorXd& q,
                                   const Parameters<double>& p, int count);

}  // namespace flexid::ancf
