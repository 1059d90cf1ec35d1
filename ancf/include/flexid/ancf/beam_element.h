// The planar ANCF Euler–Bernoulli beam element ("cable") of the paper's section 3.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "flexid/ancf/gauss.h"
#include "flexid/ancf/hermite.h"

namespace flexid::ancf {

template <typename T>
using Vector8 = Eigen::Matrix<T, 8, 1>;
template <typename T>
using Matrix8 = Eigen::Matrix<T, 8, 8>;
template <typename T>
using Vector2 = Eigen::Matrix<T, 2, 1>;

/// Gauss points per element for the two parts of the strain energy. The axial part is integrated
/// with fewer points than its polynomial degree would need: that removes the membrane locking of a
/// slender beam (L/d = 400), as the convergence table in docs/ancf.md shows.
struct BeamIntegration {
  int axial_points = 2;    ///< for EA/2 eps^2
  int bending_points = 3;  ///< for EI/2 kappa^2 (exact to degree 5; 4 changes the results by < 1e-6)
};

/// One element of length l with nodal coordinates e = (r_0, r_0', r_l, r_l') in R^8: the positions
/// [m] and slope vectors [-] of its two ends, r(x) = sum_k s_k(x) e_k (eq. 6).
///
/// Strain energy, exact for large rotations (rigid motion gives zero strain):
///   U = int_0^l ( EA/2 eps^2 + EI/2 kappa^2 ) dx,
///   eps   = |r'| - 1                       (axial strain, stretch minus one),
///   kappa = (r' x r'') / (r' . r')        (d theta / dx, the rotation rate of the tangent per unit
///                                          undeformed length: the extensible elastica's curvature).
/// Elastic forces Q^e = dU/de [N, N m], tangent stiffness K = dQ^e/de; the mass matrix
/// M = rho A int S^T S dx and gravity forces Q^g = rho A int S^T g dx are constant (eq. 7).
/// Templated on the scalar T of the coordinates (double, ceres::Jet); the parameters are double.
class BeamElement {
 public:
  /// length [m], EA [N], EI [N m^2], rhoA [kg/m].
  BeamElement(double length_m, double EA_n, double EI_nm2, double rhoA_kg_m, BeamIntegration integration = {})
      : l_(length_m), EA_(EA_n), EI_(EI_nm2), rhoA_(rhoA_kg_m),
        axial_(GaussRule::points(integration.axial_points)),
        bending_(GaussRule::points(integration.bending_points)) {
    const double l = l_;
    Eigen::Matrix4d m;  // rho A int s_i s_j dx: the Hermite beam's consistent mass matrix.
    m << 156, 22 * l, 54, -13 * l,  //
        22 * l, 4 * l * l, 13 * l, -3 * l * l,  //
        54, 13 * l, 156, -22 * l,  //
        -13 * l, -3 * l * l, -22 * l, 4 * l * l;
    m *= rhoA_ * l / 420.0;
    for (int g = 0; g < axial_.n; ++g) {
      axial_ds_[g] = HermiteShape::at(axial_.xi[g], l).ds;
      axial_w_[g] = l * axial_.weight[g] * EA_;
    }
    for (int g = 0; g < bending_.n; ++g) {
      const HermiteShape h = HermiteShape::at(bending_.xi[g], l);
      bending_ds_[g] = h.ds;
      bending_d2s_[g] = h.d2s;
      bending_w_[g] = l * bending_.weight[g] * EI_;
    }
    mass_.setZero();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) mass_.block<2, 2>(2 * i, 2 * j) = m(i, j) * Eigen::Matrix2d::Identity();
  }

  double length() const { return l_; }
  double axial_stiffness() const { return EA_; }
  double bending_stiffness() const { return EI_; }
  double mass_per_length() const { return rhoA_; }

  /// M [kg, kg m, kg m^2 blocks], constant.
  const Matrix8<double>& mass_matrix() const { return mass_; }

  /// Q^g for the gravitational acceleration g [m/s^2]: rho A g (l/2, l^2/12, l/2, -l^2/12) blockwise.
  Vector8<double> gravity_forces(const Eigen::Vector2d& g) const {
    const double w[4] = {l_ / 2, l_ * l_ / 12, l_ / 2, -l_ * l_ / 12};
    Vector8<double> q;
    for (int k = 0; k < 4; ++k) q.segment<2>(2 * k) = rhoA_ * w[k] * g;
    return q;
  }

  template <typename T>
  Vector2<T> position(const Vector8<T>& e, double xi) const {
    return combine(HermiteShape::at(xi, l_).s, e);
  }
  template <typename T>
  Vector2<T> slope(const Vector8<T>& e, double xi) const {
    return combine(HermiteShape::at(xi, l_).ds, e);
  }
  template <typename T>
  T axial_strain(const Vector8<T>& e, double xi) const {
    using std::sqrt;
    const Vector2<T> a = slope(e, xi);
    return sqrt(a.squaredNorm()) - T(1.0);
  }
  template <typename T>
  T curvature(const Vector8<T>& e, double xi) const {
    const HermiteShape h = HermiteShape::at(xi, l_);
    const Vector2<T> a = combine(h.ds, e), b = combine(h.d2s, e);
    return (a[0] * b[1] - a[1] * b[0]) / a.squaredNorm();
  }

  /// U [J].
  template <typename T>
  T strain_energy(const Vector8<T>& e) const;

  /// Q^e = dU/de into *forces; K = dQ^e/de into *stiffness when it is not null. The shape
  /// functions at the Gauss points are precomputed; K is assembled on its upper block triangle
  /// and mirrored (it is a Hessian).
  template <typename T>
  void elastic_forces(const Vector8<T>& e, Vector8<T>* forces, Matrix8<T>* stiffness) const;

  /// The Gauss rules in use.
  const GaussRule& axial_rule() const { return axial_; }
  const GaussRule& bending_rule() const { return bending_; }

 private:
  template <typename T>
  static Vector2<T> combine(const std::array<double, 4>& s, const Vector8<T>& e) {
    Vector2<T> r = s[0] * e.template segment<2>(0);
    for (int k = 1; k < 4; ++k) r += s[k] * e.template segment<2>(2 * k);
    return r;
  }

  double l_, EA_, EI_, rhoA_;
  GaussRule axial_, bending_;
  // Shape-function derivatives at the Gauss points and the weights l w_g EA, l w_g EI.
  std::array<std::array<double, 4>, 5> axial_ds_{}, bending_ds_{}, bending_d2s_{};
  std::array<double, 5> axial_w_{}, bending_w_{};
  Matrix8<double> mass_;
};

}  // namespace flexid::ancf
