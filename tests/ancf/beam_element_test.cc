// Physics identities of the planar ANCF beam element: zero strain under rigid motion, forces as the
// gradient of the energy, the tangent stiffness against central differences, the mass matrix.
#include "flexid/ancf/beam_element.h"

#include <cmath>

#include <gtest/gtest.h>

namespace flexid::ancf {
namespace {

// A 1 mm wire element of 50 mm: the paper's beam in 8 elements.
BeamElement wire_element() {
  const double d = 1e-3, E = 2e11, A = M_PI * d * d / 4, I = M_PI * std::pow(d, 4) / 64, l = 0.05;
  return BeamElement(l, E * A, E * I, 7850 * A);
}

Vector8<double> rigid_placement(double l, double angle, const Eigen::Vector2d& origin) {
  const Eigen::Vector2d t(std::cos(angle), std::sin(angle));
  Vector8<double> e;
  e << origin, t, origin + l * t, t;
  return e;
}

Vector8<double> bent(double l) {
  // A quarter-circle arc of the element's length, slightly stretched: strain and curvature nonzero.
  const double R = 2 * l / M_PI, s = 1.002;
  Vector8<double> e;
  e << 0.1, 0.2, s, 0.0, 0.1 + s * R, 0.2 + s * R, 0.0, s;
  return e;
}

TEST(BeamElement, RigidMotionGivesZeroStrainAndForce) {
  const BeamElement el = wire_element();
  for (double angle : {0.0, 0.7, 2.5, -1.9}) {
    const Vector8<double> e = rigid_placement(el.length(), angle, {0.3, -0.1});
    Vector8<double> Q;
    el.elastic_forces(e, &Q, static_cast<Matrix8<double>*>(nullptr));
    // Exact zero up to round-off of the slope's length (|t| = 1 to 1e-16): forces ~ EA * 1e-16.
    EXPECT_LT(Q.cwiseAbs().maxCoeff(), 1e-16 * el.axial_stiffness() * 10) << "angle " << angle;
    EXPECT_NEAR(el.strain_energy(e), 0.0, 1e-20);
  }
}

TEST(BeamElement, ForcesAreTheGradientOfTheEnergy) {
  const BeamElement el = wire_element();
  const Vector8<double> e = bent(el.length());
  Vector8<double> Q;
  el.elastic_forces(e, &Q, static_cast<Matrix8<double>*>(nullptr));
  for (int i = 0; i < 8; ++i) {
    const double h = 1e-7;
    Vector8<double> ep = e, em = e;
    ep[i] += h;
    em[i] -= h;
    const double fd = (el.strain_energy(ep) - el.strain_energy(em)) / (2 * h);
    // Central differences: truncation ~h^2 U''' and round-off ~eps U / h; relative 1e-6 is safe.
    EXPECT_NEAR(Q[i], fd, 1e-6 * Q.cwiseAbs().maxCoeff()) << "dof " << i;
  }
}

TEST(BeamElement, TangentStiffnessMatchesCentralDifferences) {
  const BeamElement el = wire_element();
  const Vector8<double> e = bent(el.length());
  Vector8<double> Q;
  Matrix8<double> K;
  el.elastic_forces(e, &Q, &K);
  EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-12 * K.cwiseAbs().maxCoeff()) << "K is a Hessian";
  for (int j = 0; j < 8; ++j) {
    const double h = 1e-7;
    Vector8<double> ep = e, em = e, Qp, Qm;
    ep[j] += h;
    em[j] -= h;
    el.elastic_forces(ep, &Qp, static_cast<Matrix8<double>*>(nullptr));
    el.elastic_forces(em, &Qm, static_cast<Matrix8<double>*>(nullptr));
    const Vector8<double> fd = (Qp - Qm) / (2 * h);
    EXPECT_LT((K.col(j) - fd).cwiseAbs().maxCoeff(), 1e-6 * K.cwiseAbs().maxCoeff()) << "column " << j;
  }
}

TEST(BeamElement, MassMatrixCarriesTheElementMass) {
  const BeamElement el = wire_element();
  // A rigid translation by u: kinetic energy u^T M u / 2 = m |u|^2 / 2 with m = rho A l.
  Vector8<double> u;
  u << 1, 0, 0, 0, 1, 0, 0, 0;
  const double m = el.mass_per_length() * el.length();
  EXPECT_NEAR(u.dot(el.mass_matrix() * u), m, 1e-15 * m);
  // Gravity forces on a translation: the weight.
  const Vector8<double> g = el.gravity_forces({0, -9.81});
  EXPECT_NEAR(u.dot(g) * 0 + g[1] + g[5], -9.81 * m, 1e-15 * m * 9.81);
}

}  // namespace
}  // namespace flexid::ancf
