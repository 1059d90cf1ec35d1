// Small oscillations of a plate about an equilibrium: the linearised model's natural frequencies.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/modal.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/plate_model.h"

namespace flexid::ancf {

/// The `count` lowest modes of M(q) dq'' + K_t(q) dq = 0 about the equilibrium q (K_t the tangent
/// stiffness, the tip body's gravity stiffness included), sorted by frequency: a dense generalized
/// symmetric eigenproblem (fine up to ~1000 coordinates: 0.1 s at the 8 x 4 mesh's 480).
std::vector<Mode> linearized_modes(const PlateModel& model, const Eigen::VectorXd& q, const Parameters<double>& p,
                                   int count);

}  // namespace flexid::ancf
