#include "flexid/ancf/plate.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "flexid/ancf/errors.h"

namespace flexid::ancf {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw ModelError("plate: " + what);
}
}  // namespace

void PlateSpec::validate() const {
  require(length_m > 0.0 && std::isfinite(length_m), "length_m must be positive");
  require(width_m > 0.0 && std::isfinite(width_m), "width_m must be positive");
  require(thickness_m > 0.0 && thickness_m <= 0.1 * std::min(length_m, width_m) * (1 + 1e-12),
          "thickness_m must be positive and at most a tenth of the plate's length and width (Kirchhoff theory)");
  require(density_kg_m3 > 0.0, "density_kg_m3 must be positive");
  try {
    material.validate();
  } catch (const std::invalid_argument& e) {
    throw ModelError(e.what());
  }
  require(elements_x >= 1 && elements_x <= 64 && elements_y >= 1 && elements_y <= 64, "mesh must be 1..64 elements each way");
  for (int n : {integration.membrane_along, integration.membrane_across, integration.shear_points,
                integration.bending_points})
    require(n >= 1 && n <= 5, "Gauss points must be 1..5 per direction");
  require(std::abs(marker_attachment_m) <= 0.5 * width_m * (1 + 1e-12), "the marker must be on the free edge");
  if (tip_body) {
    require(tip_body->mass_kg > 0.0, "tip_body mass_kg must be positive");
    require(std::abs(tip_body->attachment_m) <= 0.5 * width_m * (1 + 1e-12), "the tip body must be on the free edge");
    const Eigen::Matrix3d& J = tip_body->inertia_kg_m2;
    require(J.allFinite() && (J - J.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1 + J.cwiseAbs().maxCoeff()),
            "tip_body inertia must be symmetric");
    // int rho xi xi^T = tr(J)/2 I - J must be positive semidefinite (the triangle inequalities).
    const Eigen::Matrix3d S = 0.5 * J.trace() * Eigen::Matrix3d::Identity() - J;
    const double tol = 1e-12 * (1 + J.cwiseAbs().maxCoeff());
    require(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().minCoeff() >= -tol,
            "tip_body inertia is not that of a body (its principal moments violate the triangle inequality)");
  }
  require(gravity_m_s2.allFinite(), "gravity must be finite");
  require(damping.alpha_per_s >= 0.0 && damping.beta_s >= 0.0, "damping must not be negative");
}

}  // namespace flexid::ancf
