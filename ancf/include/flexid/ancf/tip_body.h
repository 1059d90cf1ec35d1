// A rigid tip body fixed to the beam's free end through the end node's position and slope vector.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace flexid::ancf {

template <typename T>
using Vector4 = Eigen::Matrix<T, 4, 1>;

/// A rigid body rigidly attached to a node q = (r, s) in R^4: position r [m] and slope vector s
/// (the paper's "element using nodal slopes"). The tip frame is t = s / |s| and n = t rotated +90 deg;
/// the centre of mass sits at p(q) = r + c_t t + c_n n and the body turns with theta = atan2(s_y, s_x).
///
/// Kinetic energy T = m/2 |dp/dt|^2 + J/2 (dtheta/dt)^2, so with Jp = dp/dq, Jth = dtheta/dq:
///   generalized inertia force  Q_in = m Jp^T p'' + J Jth^T theta''      (p'' = Jp q'' + dJp/dt q')
///   mass matrix                M    = m Jp^T Jp + J Jth^T Jth           [kg, kg m, kg m^2]
///   gravity                    Q_g  = m Jp^T g                          [N, N m]
/// m [kg], c [m] in the tip frame, J [kg m^2] about the centre of mass.
class TipBody {
 public:
  TipBody(double mass_kg, const Eigen::Vector2d& com_offset_m, double inertia_kg_m2)
      : m_(mass_kg), c_(com_offset_m), J_(inertia_kg_m2) {
    A_ << c_[0], -c_[1], c_[1], c_[0];  // c_t I + c_n R
  }

  double mass() const { return m_; }
  const Eigen::Vector2d& com_offset() const { return c_; }
  double inertia() const { return J_; }

  /// A point fixed in the tip frame at offset o = (along t, along n) [m].
  template <typename T>
  static Eigen::Matrix<T, 2, 1> point(const Vector4<T>& q, const Eigen::Vector2d& o) {
    using std::sqrt;
    const Eigen::Matrix<T, 2, 1> s = q.template tail<2>();
    const T len = sqrt(s.squaredNorm());
    const Eigen::Matrix<T, 2, 1> t = s / len, n(-t[1], t[0]);
    return q.template head<2>() + o[0] * t + o[1] * n;
  }

  /// Velocity of that point for the node velocity v = dq/dt.
  template <typename T>
  static Eigen::Matrix<T, 2, 1> point_velocity(const Vector4<T>& q, const Vector4<T>& v, const Eigen::Vector2d& o) {
    Eigen::Matrix2d A;
    A << o[0], -o[1], o[1], o[0];
    return v.template head<2>() + direction_derivative(q, A, v);
  }

  template <typename T>
  Eigen::Matrix<T, 2, 1> centre_of_mass(const Vector4<T>& q) const {
    return point(q, c_);
  }

  /// Q_in (mass_factor multiplies m and J).
  template <typename T, typename P>
  Vector4<T> inertia_forces(const Vector4<T>& q, const Vector4<T>& v, const Vector4<T>& a, const P& mass_factor) const {
    using std::sqrt;
    const Eigen::Matrix<T, 2, 1> s = q.template tail<2>(), w = v.template tail<2>(), as = a.template tail<2>();
    const T s2 = s.squaredNorm(), len = sqrt(s2), len3 = s2 * len;
    const T sw = s.dot(w), ww = w.squaredNorm();
    // Df = A / |s| - A s s^T / |s|^3 ; D2f[w, w] = -2 A w (s.w)/|s|^3 - A s (w.w)/|s|^3 + 3 A s (s.w)^2/|s|^5
    const Eigen::Matrix<T, 2, 2> Df = A_.cast<T>() / len - (A_ * s) * s.transpose() / len3;
    const Eigen::Matrix<T, 2, 1> d2f =
        (A_ * w) * (-2.0 * sw / len3) + (A_ * s) * (-ww / len3 + 3.0 * sw * sw / (len3 * s2));
    const Eigen::Matrix<T, 2, 1> pdd = a.template head<2>() + Df * as + d2f;
    // theta: grad = s_perp / |s|^2, D2theta[w, w] = -2 (s x w)(s . w) / |s|^4
    const Eigen::Matrix<T, 2, 1> gth(-s[1] / s2, s[0] / s2);
    const T sxw = s[0] * w[1] - s[1] * w[0];
    const T thdd = gth.dot(as) - 2.0 * sxw * sw / (s2 * s2);
    Vector4<T> f;
    const T m = mass_factor * m_, J = mass_factor * J_;
    f.template head<2>() = m * pdd;
    f.template tail<2>() = m * (Df.transpose() * pdd) + (J * thdd) * gth;
    return f;
  }

  /// M(q), the 4 x 4 generalized mass matrix (double: it enters the iteration matrix only).
  Eigen::Matrix4d mass_matrix(const Vector4<double>& q, double mass_factor = 1.0) const {
    const Eigen::Vector2d s = q.tail<2>();
    const double s2 = s.squaredNorm(), len = std::sqrt(s2);
    const Eigen::Matrix2d Df = A_ / len - (A_ * s) * s.transpose() / (s2 * len);
    const Eigen::Vector2d gth(-s[1] / s2, s[0] / s2);
    Eigen::Matrix<double, 2, 4> Jp;
    Jp << Eigen::Matrix2d::Identity(), Df;
    Eigen::Matrix4d M = m_ * Jp.transpose() * Jp;
    M.bottomRightCorner<2, 2>() += J_ * gth * gth.transpose();
    return mass_factor * M;
  }

  /// Q_g = m Jp^T g for the gravitational acceleration g [m/s^2].
  template <typename T, typename P>
  Vector4<T> gravity_forces(const Vector4<T>& q, const Eigen::Vector2d& g, const P& mass_factor) const {
    using std::sqrt;
    const Eigen::Matrix<T, 2, 1> s = q.template tail<2>();
    const T s2 = s.squaredNorm(), len = sqrt(s2);
    const Eigen::Matrix<T, 2, 2> Df = A_.cast<T>() / len - (A_ * s) * s.transpose() / (s2 * len);
    Vector4<T> f;
    f.template head<2>() = (mass_factor * m_) * g.cast<T>();
    f.template tail<2>() = (mass_factor * m_) * (Df.transpose() * g.cast<T>());
    return f;
  }

  /// dQ_g/dq (symmetric: the Hessian of m g . p(q)).
  Eigen::Matrix4d gravity_stiffness(const Vector4<double>& q, const Eigen::Vector2d& g, double mass_factor = 1.0) const {
    const Eigen::Vector2d s = q.tail<2>(), b = A_.transpose() * g;
    const double s2 = s.squaredNorm(), len = std::sqrt(s2), len3 = s2 * len, bs = b.dot(s);
    Eigen::Matrix2d H = -(b * s.transpose() + s * b.transpose()) / len3 + (3.0 * bs / (len3 * s2)) * s * s.transpose();
    H.diagonal().array() -= bs / len3;
    Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
    K.bottomRightCorner<2, 2>() = mass_factor * m_ * H;
    return K;
  }

  /// m/2 |dp/dt|^2 + J/2 (dtheta/dt)^2 [J].
  double kinetic_energy(const Vector4<double>& q, const Vector4<double>& v) const {
    const Eigen::Vector4d Mv = mass_matrix(q) * v;
    return 0.5 * v.dot(Mv);
  }

  /// -m g . p(q) [J].
  double potential_energy(const Vector4<double>& q, const Eigen::Vector2d& g) const {
    return -m_ * g.dot(centre_of_mass(q));
  }

 private:
  // d/dt of (A s / |s|) for s' = w: A w / |s| - A s (s . w) / |s|^3.
  template <typename T>
  static Eigen::Matrix<T, 2, 1> direction_derivative(const Vector4<T>& q, const Eigen::Matrix2d& A, const Vector4<T>& v) {
    using std::sqrt;
    const Eigen::Matrix<T, 2, 1> s = q.template tail<2>(), w = v.template tail<2>();
    const T s2 = s.squaredNorm(), len = sqrt(s2);
    return (A * w) / len - (A * s) * (s.dot(w) / (s2 * len));
  }

  double m_;
  Eigen::Vector2d c_;
  double J_;
  Eigen::Matrix2d A_;  // maps s/|s| to the offset: c_t t + c_n n = A s / |s|
};

}  // namespace flexid::ancf
