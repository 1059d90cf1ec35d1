// Identities of the 48-dof ANCF plate element: rigid motion gives zero strain and force, forces are
// the energy's gradient and the tangent stiffness its Hessian (central differences), the mass matrix
// and gravity vector equal their direct Gauss integrals, pure bending has the expected curvature.
#include "flexid/ancf/plate_element.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace flexid::ancf {
namespace {

// A 100 x 102 mm steel element of the paper's 0.4 mm plate (its 4 x 2 mesh).
PlateElement steel_element(PlateIntegration integ = {}, double h = 0.4e-3) {
  return PlateElement(0.1, 0.102, h, 7850, PlateMaterial::isotropic(2e11, 0.3), integ);
}

// Nodal coordinates of the element placed flat, then rotated by R and moved by o.
Vector48<double> placed(const PlateElement& el, const Eigen::Matrix3d& R, const Eigen::Vector3d& o) {
  Vector48<double> e;
  for (int n = 0; n < 4; ++n) {
    const double p1 = (n & 1) * el.length(), p2 = (n >> 1) * el.width();
    e.segment<3>(12 * n) = o + R * Eigen::Vector3d(p1, p2, 0);
    e.segment<3>(12 * n + 3) = R.col(0);
    e.segment<3>(12 * n + 6) = R.col(1);
    e.segment<3>(12 * n + 9).setZero();
  }
  return e;
}

// A generally deformed element: flat, then a smooth perturbation of every coordinate.
Vector48<double> deformed(const PlateElement& el) {
  Vector48<double> e = placed(el, Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                              {0.01, -0.02, 0.03});
  for (int i = 0; i < 48; ++i) {
    const double scale = (i % 12) < 3 ? 0.005 : ((i % 12) < 9 ? 0.05 : 0.5);
    e[i] += scale * std::sin(1.7 * i + 0.3);
  }
  return e;
}

TEST(PlateElement, RigidMotionGivesZeroStrainAndForce) {
  const PlateElement el = steel_element();
  for (double angle : {0.0, 0.9, 2.8}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
    const Vector48<double> e = placed(el, R, {0.2, -0.1, 0.4});
    Vector48<double> Q;
    el.elastic_forces<double>(e, &Q, nullptr);
    // Zero up to the round-off of R (1e-16): forces ~ A11 * 1e-16 * element size.
    EXPECT_LT(Q.cwiseAbs().maxCoeff(), 1e-16 * el.membrane_stiffness()(0, 0) * 10) << "angle " << angle;
    EXPECT_NEAR(el.strain_energy(e), 0.0, 1e-18);
    for (double xi : {0.1, 0.5, 0.93}) {
      EXPECT_LT(el.membrane_strains(e, xi, 1 - xi).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT(el.curvatures(e, xi, 0.3).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(PlateElement, CylindricalBendingHasTheArcCurvature) {
  // Nodes on a cylinder of radius R about the p2 axis, exact positions and slopes: kappa_11 = 1/R
  // (sign: n = r_1 x r_2), kappa_22 = kappa_12 = 0 up to the cubic interpolation of the arc, whose
  // relative error is of order (a/R)^2 / 10 = 1e-3 for the angle a/R = 0.1.
  const PlateElement el = steel_element();
  const double R = 1.0;
  Vector48<double> e;
  for (int n = 0; n < 4; ++n) {
    const double p1 = (n & 1) * el.length(), p2 = (n >> 1) * el.width(), th = p1 / R;
    e.segment<3>(12 * n) << R * std::sin(th), p2, R * (1 - std::cos(th));
    e.segment<3>(12 * n + 3) << std::cos(th), 0, std::sin(th);
    e.segment<3>(12 * n + 6) << 0, 1, 0;
    e.segment<3>(12 * n + 9).setZero();
  }
  const Eigen::Vector3d k0 = el.curvatures(e, 0.0, 0.5);
  // n = r_1 x r_2 = (cos, 0, sin) x (0, 1, 0) = (-sin, 0, cos); r_11 = (-sin, 0, cos)/R: kappa = +1/R.
  EXPECT_NEAR(k0[0], 1.0 / R, 2e-3 / R);
  EXPECT_NEAR(k0[1], 0.0, 1e-12);
  EXPECT_NEAR(k0[2], 0.0, 1e-12);
  EXPECT_NEAR(el.curvatures(e, 0.5, 0.5)[0], 1.0 / R, 2e-3 / R);
  // Energy of the bent element: D/2 kappa^2 a b, within the interpolation error of the arc.
  const double D = 2e11 * std::pow(0.4e-3, 3) / (12 * (1 - 0.09));
  const double U = el.strain_energy(e);
  const double Ub = 0.5 * D / (R * R) * el.length() * el.width();
  EXPECT_GT(U, Ub * 0.99);  // the membrane part only adds (under-integrated, it stays small)
  EXPECT_LT(U, Ub * 1.05);
}

TEST(PlateElement, ForcesAreTheGradientOfTheEnergy) {
  // The thick case (h = a) makes bending and membrane terms comparable, so an error in either shows
  // against the largest entry (at h = 0.4 mm the membrane terms are 1e5 times the bending ones).
  for (const PlateIntegration& integ : {PlateIntegration{}, PlateIntegration::full()})
   for (double h : {0.4e-3, 0.1}) {
    const PlateElement el = steel_element(integ, h);
    const Vector48<double> e = deformed(el);
    Vector48<double> Q;
    el.elastic_forces<double>(e, &Q, nullptr);
    const double qmax = Q.cwiseAbs().maxCoeff();
    for (int i = 0; i < 48; ++i) {
      const double h = 1e-7;
      Vector48<double> ep = e, em = e;
      ep[i] += h;
      em[i] -= h;
      const double fd = (el.strain_energy(ep) - el.strain_energy(em)) / (2 * h);
      // Central differences: truncation ~h^2 U''' and round-off ~eps U / h; 1e-6 of the largest is safe.
      EXPECT_NEAR(Q[i], fd, 1e-6 * qmax) << "dof " << i;
    }
  }
}

TEST(PlateElement, TangentStiffnessMatchesCentralDifferences) {
  // The thick case (h = a) makes bending and membrane terms comparable, so an error in either shows
  // against the largest entry (at h = 0.4 mm the membrane terms are 1e5 times the bending ones).
  for (const PlateIntegration& integ : {PlateIntegration{}, PlateIntegration::full()})
   for (double h : {0.4e-3, 0.1}) {
    const PlateElement el = steel_element(integ, h);
    const Vector48<double> e = deformed(el);
    Vector48<double> Q;
    MatrixXT<double> K;
    el.elastic_forces<double>(e, &Q, &K);
    const double kmax = K.cwiseAbs().maxCoeff();
    EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-12 * kmax) << "K is a Hessian";
    for (int j = 0; j < 48; ++j) {
      const double h = 1e-7 * ((j % 12) < 3 ? 0.1 : 1.0);
      Vector48<double> ep = e, em = e, Qp, Qm;
      ep[j] += h;
      em[j] -= h;
      el.elastic_forces<double>(ep, &Qp, nullptr);
      el.elastic_forces<double>(em, &Qm, nullptr);
      const Vector48<double> fd = (Qp - Qm) / (2 * h);
      EXPECT_LT((K.col(j) - fd).cwiseAbs().maxCoeff(), 1e-6 * kmax) << "column " << j;
    }
  }
}

TEST(PlateElement, MassMatrixAndGravityEqualDirectGaussIntegration) {
  const PlateElement el = steel_element();
  // mu int S^T S dp by 4 x 4 Gauss points: exact for the bicubic products (degree 6 per direction).
  const GaussRule g = GaussRule::points(4);
  Eigen::Matrix<double, 16, 16> m = Eigen::Matrix<double, 16, 16>::Zero();
  Eigen::Matrix<double, 16, 1> s = Eigen::Matrix<double, 16, 1>::Zero();
  for (int i = 0; i < g.n; ++i)
    for (int j = 0; j < g.n; ++j) {
      const Eigen::Matrix<double, 1, 16> S = el.shape(g.xi[i], g.xi[j]).row(0);
      const double w = g.weight[i] * g.weight[j] * el.length() * el.width() * el.mass_per_area();
      m += w * S.transpose() * S;
      s += w * S.transpose();
    }
  const auto& M = el.mass_matrix();
  double err = 0.0;
  for (int a = 0; a < 16; ++a)
    for (int b = 0; b < 16; ++b) {
      err = std::max(err, std::abs(M(3 * a, 3 * b) - m(a, b)));
      EXPECT_EQ(M(3 * a, 3 * b + 1), 0.0);
      EXPECT_EQ(M(3 * a + 2, 3 * b + 2), M(3 * a, 3 * b));
    }
  EXPECT_LT(err, 1e-14 * m.cwiseAbs().maxCoeff());
  const Eigen::Vector3d gv(0.3, -9.81, 1.2);
  const Vector48<double> Qg = el.gravity_forces(gv);
  for (int a = 0; a < 16; ++a)
    EXPECT_LT((Qg.segment<3>(3 * a) - s[a] * gv).norm(), 1e-14 * s.cwiseAbs().maxCoeff() * gv.norm());
  // A rigid translation u: u^T M u = the element mass, u . Q^g = its weight along u.
  Vector48<double> u = Vector48<double>::Zero();
  for (int n = 0; n < 4; ++n) u.segment<3>(12 * n) << 0, 1, 0;
  const double mass = el.mass_per_area() * el.length() * el.width();
  EXPECT_NEAR(u.dot(M * u), mass, 1e-14 * mass);
  EXPECT_NEAR(u.dot(Qg), -9.81 * mass, 1e-13 * mass);
}

TEST(PlateElement, ShapeFunctionsInterpolateTheNodalCoordinates) {
  const PlateElement el = steel_element();
  const Vector48<double> e = deformed(el);
  for (int n = 0; n < 4; ++n) {
    const PlateElement::Shape s = el.shape(n & 1, n >> 1);
    EXPECT_LT((PlateElement::combine(s, 0, e) - e.segment<3>(12 * n)).norm(), 1e-15);
    EXPECT_LT((PlateElement::combine(s, 1, e) - e.segment<3>(12 * n + 3)).norm(), 1e-14);
    EXPECT_LT((PlateElement::combine(s, 2, e) - e.segment<3>(12 * n + 6)).norm(), 1e-14);
    EXPECT_LT((PlateElement::combine(s, 5, e) - e.segment<3>(12 * n + 9)).norm(), 1e-12);
  }
}

TEST(PlateElement, MembranePatchTest) {
  // Four elements around a shared centre node under a uniform stretch and shear,
  // r(p1, p2) = F (p1, p2, 0)^T with a constant F: every strain is the same everywhere
  // (eps = (F^T F - I) / 2 on the p1, p2 block), so each element's energy is 1/2 eps^T A eps a b and
  // the four elements' forces on the centre node cancel (a constant stress is in equilibrium; the
  // sample grids integrate the virtual strains of bicubic fields exactly). Round-off ~1e-16 A.
  const PlateElement el = steel_element();
  Eigen::Matrix3d F;
  F << 1.001, 0.0003, 0, -0.0002, 0.9996, 0, 0.0004, 0.0001, 1;
  auto element = [&](int ei, int ej) {
    Vector48<double> e;
    for (int n = 0; n < 4; ++n) {
      const double p1 = (ei + (n & 1)) * el.length(), p2 = (ej + (n >> 1)) * el.width();
      e.segment<3>(12 * n) = F * Eigen::Vector3d(p1, p2, 0);
      e.segment<3>(12 * n + 3) = F.col(0);
      e.segment<3>(12 * n + 6) = F.col(1);
      e.segment<3>(12 * n + 9).setZero();
    }
    return e;
  };
  const Eigen::Matrix3d C = F.transpose() * F;
  const Eigen::Vector3d eps(0.5 * (C(0, 0) - 1), 0.5 * (C(1, 1) - 1), 0.5 * C(0, 1));
  const Eigen::Matrix3d& A = el.membrane_stiffness();
  const double U = 0.5 * eps.dot(A * eps) * el.length() * el.width();
  Eigen::Matrix<double, 12, 1> centre = Eigen::Matrix<double, 12, 1>::Zero();
  double fmax = 0.0;
  for (int ei = 0; ei < 2; ++ei)
    for (int ej = 0; ej < 2; ++ej) {
      const Vector48<double> e = element(ei, ej);
      EXPECT_NEAR(el.strain_energy(e), U, 1e-9 * U);
      Vector48<double> Q;
      el.elastic_forces<double>(e, &Q, nullptr);
      fmax = std::max(fmax, Q.cwiseAbs().maxCoeff());
      const int local = (1 - ei) + 2 * (1 - ej);  // the centre node in this element
      centre += Q.segment<12>(12 * local);
    }
  EXPECT_GT(fmax, 1.0);  // the elements carry forces
  EXPECT_LT(centre.cwiseAbs().maxCoeff(), 1e-9 * fmax);
}

}  // namespace
}  // namespace flexid::ancf
