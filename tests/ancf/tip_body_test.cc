// Identities of the rigid tip body on the end node (r, r'): its mass matrix, its forces as
// derivatives of its energies (central differences), and the point-mass limit.
#include <cmath>

#include <gtest/gtest.h>

#include "flexid/ancf/tip_body.h"

namespace flexid::ancf {
namespace {

// A node off the axis with a stretched, rotated slope, and a body with offset and inertia.
const Eigen::Vector4d kQ(0.31, -0.12, 0.8, -0.65);
const Eigen::Vector4d kV(0.4, -1.1, 2.0, 0.7);
const Eigen::Vector4d kA(-3.0, 5.0, -8.0, 11.0);
TipBody body() { return TipBody(0.020, Eigen::Vector2d(0.012, -0.004), 3.0e-6); }

TEST(TipBody, TranslationCarriesTheWholeMass) {
  const TipBody b = body();
  const Eigen::Matrix4d M = b.mass_matrix(kQ);
  for (const Eigen::Vector4d& u : {Eigen::Vector4d(1, 0, 0, 0), Eigen::Vector4d(0, 1, 0, 0)})
    EXPECT_NEAR(u.dot(M * u), b.mass(), 1e-15);  // u^T M u = m for a rigid translation, exactly
  EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TipBody, GravityForcesAreMinusTheGradientOfThePotential) {
  const TipBody b = body();
  const Eigen::Vector2d g(0, -9.81);
  const Eigen::Vector4d Q = b.gravity_forces<double>(kQ, g, 1.0);
  const Eigen::Matrix4d K = b.gravity_stiffness(kQ, g);
  for (int i = 0; i < 4; ++i) {
    const double h = 1e-6;  // central differences: error ~h^2 U''' ~ 1e-12, round-off ~1e-16 / h
    Eigen::Vector4d qp = kQ, qm = kQ;
    qp[i] += h, qm[i] -= h;
    EXPECT_NEAR(Q[i], -(b.potential_energy(qp, g) - b.potential_energy(qm, g)) / (2 * h), 1e-9) << i;
    const Eigen::Vector4d dQ = (b.gravity_forces<double>(qp, g, 1.0) - b.gravity_forces<double>(qm, g, 1.0)) / (2 * h);
    EXPECT_LT((K.col(i) - dQ).cwiseAbs().maxCoeff(), 1e-8) << i;
  }
}

// Lagrange: Q_in = d/dt (dT/dv) - dT/dq along q(t) = q + v t + a t^2 / 2, by central differences in t
// and q of the kinetic energy (the quadratic velocity terms included).
TEST(TipBody, InertiaForcesAreLagrangesEquations) {
  const TipBody b = body();
  auto dT_dv = [&](const Eigen::Vector4d& q, const Eigen::Vector4d& v) { return Eigen::Vector4d(b.mass_matrix(q) * v); };
  const double h = 1e-5;
  auto q_at = [&](double t) { return Eigen::Vector4d(kQ + kV * t + 0.5 * kA * t * t); };
  auto v_at = [&](double t) { return Eigen::Vector4d(kV + kA * t); };
  const Eigen::Vector4d ddt = (dT_dv(q_at(h), v_at(h)) - dT_dv(q_at(-h), v_at(-h))) / (2 * h);
  Eigen::Vector4d dTdq;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector4d qp = kQ, qm = kQ;
    qp[i] += h, qm[i] -= h;
    dTdq[i] = (b.kinetic_energy(qp, kV) - b.kinetic_energy(qm, kV)) / (2 * h);
  }
  const Eigen::Vector4d Q = b.inertia_forces<double>(kQ, kV, kA, 1.0);
  EXPECT_LT((Q - (ddt - dTdq)).cwiseAbs().maxCoeff(), 1e-7 * Q.cwiseAbs().maxCoeff());
  // With no velocity the force is M a exactly.
  const Eigen::Vector4d Q0 = b.inertia_forces<double>(kQ, Eigen::Vector4d::Zero(), kA, 1.0);
  EXPECT_LT((Q0 - b.mass_matrix(kQ) * kA).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TipBody, ZeroOffsetAndInertiaIsAPointMass) {
  const TipBody b(0.020, Eigen::Vector2d::Zero(), 0.0);
  const Eigen::Vector4d Q = b.inertia_forces<double>(kQ, kV, kA, 1.0);
  EXPECT_NEAR(Q[0], 0.020 * kA[0], 1e-16);
  EXPECT_NEAR(Q[1], 0.020 * kA[1], 1e-16);
  EXPECT_EQ(Q[2], 0.0);
  EXPECT_EQ(Q[3], 0.0);
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M(0, 0) = M(1, 1) = 0.020;
  EXPECT_LT((b.mass_matrix(kQ) - M).cwiseAbs().maxCoeff(), 1e-18);
  EXPECT_LT(b.gravity_stiffness(kQ, {0, -9.81}).cwiseAbs().maxCoeff(), 1e-18);
  EXPECT_NEAR(b.centre_of_mass<double>(kQ).x(), kQ[0], 1e-18);
}

}  // namespace
}  // namespace flexid::ancf
