// A rigid body attached to a point of the plate through the position and the two slopes there.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "flexid/ancf/plate_element.h"

namespace flexid::ancf {

template <typename T>
using Vector9 = Eigen::Matrix<T, 9, 1>;

/// A body fixed to a point of the plate with coordinates y = (r, r_1, r_2) in R^9 (position [m], the
/// two surface slopes [-]). Its material point with body coordinates xi = (xi_t, xi_w, xi_n) sits at
///   x = r + xi_t r_1 + xi_w r_2 + xi_n n,  n = r_2 x r_1,
/// i.e. along the plate (t), across it (w) and along its normal (n, +y for a plate in the x-z plane
/// with p1 along x and p2 along z). While the plate is unstrained at the attachment (r_1, r_2
/// orthonormal) this frame is orthonormal and the body exactly rigid; a membrane strain eps there
/// deforms it by O(eps) (below 1e-4 in a steel plate). With b = (r, r_1, r_2, n) and the body's mass
/// moments Mhat = int rho (1, xi)(1, xi)^T dV = [[m, m c^T], [m c, Theta]] (c the centre of mass,
/// Theta = m c c^T + tr(J)/2 I - J with J the inertia tensor about the centre of mass):
///   kinetic energy T = 1/2 sum_ab Mhat_ab b_a' . b_b',
///   inertia forces Q_in = Jb^T (Mhat x I3) (Jb y'' + (0, 0, 0, 2 r_2' x r_1')),  Jb = db/dy,
///   gravity Q_g = Jb^T (Mhat x I3)(g, 0, 0, 0)-column, exact (Lagrange's equations of the 12 b's).
class PlateTipBody {
 public:
  /// m [kg], c [m] and J [kg m^2] (about the centre of mass) in the body frame (t, w, n).
  PlateTipBody(double mass_kg, const Eigen::Vector3d& com_twn_m, const Eigen::Matrix3d& inertia_twn_kg_m2)
      : m_(mass_kg) {
    moments_.setZero();
    moments_(0, 0) = m_;
    moments_.block<3, 1>(1, 0) = m_ * com_twn_m;
    moments_.block<1, 3>(0, 1) = m_ * com_twn_m.transpose();
    moments_.block<3, 3>(1, 1) = m_ * com_twn_m * com_twn_m.transpose() +
                                 0.5 * inertia_twn_kg_m2.trace() * Eigen::Matrix3d::Identity() - inertia_twn_kg_m2;
  }

  double mass() const { return m_; }
  /// Mhat, the 4 x 4 mass moments [kg, kg m, kg m^2].
  const Eigen::Matrix4d& moments() const { return moments_; }

  /// The world position of body point xi = (t, w, n) [m].
  template <typename T>
  static Vec3<T> point(const Vector9<T>& y, const Eigen::Vector3d& xi) {
    const Vec3<T> r1 = y.template segment<3>(3), r2 = y.template segment<3>(6);
    return y.template head<3>() + xi[0] * r1 + xi[1] * r2 + xi[2] * PlateElement::cross(r2, r1);
  }
  template <typename T>
  static Vec3<T> point_velocity(const Vector9<T>& y, const Vector9<T>& v, const Eigen::Vector3d& xi) {
    const Vec3<T> r1 = y.template segment<3>(3), r2 = y.template segment<3>(6);
    const Vec3<T> w1 = v.template segment<3>(3), w2 = v.template segment<3>(6);
    return v.template head<3>() + xi[0] * w1 + xi[1] * w2 +
           xi[2] * (PlateElement::cross(w2, r1) + PlateElement::cross(r2, w1));
  }

  /// Q_in for velocities v and accelerations a of y (mass_factor multiplies m, c m and Theta).
  template <typename T, typename P>
  Vector9<T> inertia_forces(const Vector9<T>& y, const Vector9<T>& v, const Vector9<T>& a, const P& mass_factor) const {
    const Vec3<T> r1 = y.template segment<3>(3), r2 = y.template segment<3>(6);
    Vec3<T> bdd[4];
    bdd[0] = a.template head<3>();
    bdd[1] = a.template segment<3>(3);
    bdd[2] = a.template segment<3>(6);
    bdd[3] = PlateElement::cross<T>(a.template segment<3>(6), r1) + PlateElement::cross<T>(r2, a.template segment<3>(3)) +
             2.0 * PlateElement::cross<T>(v.template segment<3>(6), v.template segment<3>(3));
    Vec3<T> W[4];  // W_a = sum_b Mhat_ab b_b''
    for (int i = 0; i < 4; ++i) {
      W[i] = Vec3<T>::Zero();
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 3; ++c) W[i][c] += (mass_factor * moments_(i, b)) * bdd[b][c];
    }
    return pull_back<T>(r1, r2, W);
  }

  /// dQ_in / dy'' = Jb^T (Mhat x I3) Jb, the 9 x 9 mass matrix.
  Eigen::Matrix<double, 9, 9> mass_matrix(const Vector9<double>& y, double mass_factor = 1.0) const {
    const Eigen::Matrix<double, 12, 9> Jb = jacobian(y);
    Eigen::Matrix<double, 12, 12> Mb;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) Mb.block<3, 3>(3 * a, 3 * b) = moments_(a, b) * Eigen::Matrix3d::Identity();
    return mass_factor * (Jb.transpose() * Mb * Jb);
  }

  /// Q_g for the gravitational acceleration g [m/s^2].
  template <typename T, typename P>
  Vector9<T> gravity_forces(const Vector9<T>& y, const Eigen::Vector3d& g, const P& mass_factor) const {
    Vec3<T> gb[4];
    for (int a = 0; a < 4; ++a) gb[a] = (mass_factor * moments_(a, 0)) * g.cast<T>();
    return pull_back<T>(y.template segment<3>(3), y.template segment<3>(6), gb);
  }

  /// dQ_g / dy (symmetric): only n = r_2 x r_1 is not linear in y.
  Eigen::Matrix<double, 9, 9> gravity_stiffness(const Eigen::Vector3d& g, double mass_factor = 1.0) const {
    const Eigen::Vector3d w = mass_factor * moments_(3, 0) * g;  // Q_r1 += w x r_2, Q_r2 += r_1 x w
    Eigen::Matrix<double, 9, 9> K = Eigen::Matrix<double, 9, 9>::Zero();
    K.block<3, 3>(3, 6) = PlateElement::skew<double>(w);
    K.block<3, 3>(6, 3) = -PlateElement::skew<double>(w);
    return K;
  }

  double kinetic_energy(const Vector9<double>& y, const Vector9<double>& v, double mass_factor = 1.0) const {
    return 0.5 * v.dot(mass_matrix(y, mass_factor) * v);
  }
  /// -g . int rho x dV [J].
  double potential_energy(const Vector9<double>& y, const Eigen::Vector3d& g, double mass_factor = 1.0) const {
    const Eigen::Vector3d r1 = y.segment<3>(3), r2 = y.segment<3>(6);
    const Eigen::Vector3d sx = moments_(0, 0) * y.head<3>() + moments_(1, 0) * r1 + moments_(2, 0) * r2 +
                               moments_(3, 0) * r2.cross(r1);
    return -mass_factor * g.dot(sx);
  }

 private:
  // Jb^T W: Q_r = W_0, Q_r1 = W_1 + W_3 x r_2, Q_r2 = W_2 + r_1 x W_3.
  template <typename T>
  static Vector9<T> pull_back(const Vec3<T>& r1, const Vec3<T>& r2, const Vec3<T> (&W)[4]) {
    Vector9<T> q;
    q.template head<3>() = W[0];
    q.template segment<3>(3) = W[1] + PlateElement::cross<T>(W[3], r2);
    q.template segment<3>(6) = W[2] + PlateElement::cross<T>(r1, W[3]);
    return q;
  }
  static Eigen::Matrix<double, 12, 9> jacobian(const Vector9<double>& y) {
    const Eigen::Vector3d r1 = y.segment<3>(3), r2 = y.segment<3>(6);
    Eigen::Matrix<double, 12, 9> J = Eigen::Matrix<double, 12, 9>::Zero();
    J.block<9, 9>(0, 0).setIdentity();
    J.block<3, 3>(9, 3) = PlateElement::skew<double>(r2);   // d(r_2 x r_1)/dr_1
    J.block<3, 3>(9, 6) = -PlateElement::skew<double>(r1);  // d(r_2 x r_1)/dr_2
    return J;
  }

  double m_;
  Eigen::Matrix4d moments_;
};

}  // namespace flexid::ancf
