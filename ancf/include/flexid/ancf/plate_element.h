// The 48-dof ANCF beam x beam Kirchhoff plate element of the paper's section 6 (Dmitrochenko 2001):
// bicubic Hermite interpolation of the mid-surface, nonlinear membrane strains and curvatures.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "flexid/ancf/gauss.h"
#include "flexid/ancf/hermite.h"
#include "flexid/ancf/scalar.h"

namespace flexid::ancf {

template <typename T>
using Vector48 = Eigen::Matrix<T, 48, 1>;
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using MatrixXT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

/// An orthotropic material with its axes along the plate's p1 (length) and p2 (width) directions:
/// Young's moduli E11, E22 [Pa], in-plane shear modulus E12 = G12 [Pa], Poisson ratio nu12 (and
/// nu21 = nu12 E22 / E11, the paper's E11 nu21 = E22 nu12).
struct PlateMaterial {
  double E11_pa = 0.0;
  double E22_pa = 0.0;
  double E12_pa = 0.0;
  double nu12 = 0.0;

  static PlateMaterial isotropic(double E_pa, double nu) { return {E_pa, E_pa, E_pa / (2.0 * (1.0 + nu)), nu}; }
  double nu21() const { return nu12 * E22_pa / E11_pa; }
  /// Throws std::invalid_argument unless the moduli are positive and 1 - nu12 nu21 > 0.
  void validate() const {
    if (!(E11_pa > 0.0 && E22_pa > 0.0 && E12_pa > 0.0))
      throw std::invalid_argument("plate material: E11, E22 and E12 must be positive");
    if (!(nu12 > -1.0 && 1.0 - nu12 * nu21() > 0.0))
      throw std::invalid_argument("plate material: Poisson ratios must satisfy 1 - nu12 nu21 > 0");
  }
};

/// How the two parts of the strain energy are integrated. Bending: n x n Gauss points. Membrane:
/// assumed strains (reduced integration done per component): eps_11 is replaced by its interpolant
/// through a grid of `membrane_along` Gauss points along p1 x `membrane_across` along p2, eps_22 by
/// the transposed grid, eps_12 by an n x n grid of `shear_points`, and 1/2 int eps^T A eps of these
/// interpolants is integrated exactly (it is positive definite, so no spurious zero-energy modes).
/// A thin plate bent into a curved shape has small but spurious membrane strains in the bicubic
/// interpolation, and a stiffness E h against the bending stiffness E h^3 / 12 makes them lock the
/// element; the linear-in-p1 eps_11 (2 points along, as in the beam) removes that for bending along
/// the length (the Sze strip in the README shows the locking of full 4 x 4 integration). Uniform 2 x 2
/// reduced integration would leave zero-energy in-plane modes in the mesh.
struct PlateIntegration {
  int membrane_along = 2;   ///< points along p1 for eps_11 (along p2 for eps_22)
  int membrane_across = 3;  ///< points along p2 for eps_11 (along p1 for eps_22)
  int shear_points = 3;     ///< n x n points for eps_12
  int bending_points = 4;   ///< n x n points for the bending energy
  static PlateIntegration full() { return {4, 4, 4, 4}; }
};

/// One rectangular element of size a x b (along p1 x p2) and thickness h. Nodes n = i + 2 j at
/// (p1, p2) = (i a, j b), i, j in {0, 1}; each carries e_n = (r, r_1, r_2, r_12) in R^12: the
/// position [m], the slopes dr/dp1, dr/dp2 [-] and the twist d2r/dp1dp2 [1/m], so
/// e = (e_0, e_1, e_2, e_3) in R^48 and r(p1, p2) = sum_m S_m(p1, p2) e_m over the 16 vectors
/// e_m = e[3m .. 3m+2], m = 4 n + t, t = 0 (r), 1 (r_1), 2 (r_2), 3 (r_12), with
///   S_m(p1, p2) = s_k(p1; a) s_l(p2; b),  k = 2 i + (t & 1),  l = 2 j + (t >> 1),
/// the beam's Hermite functions s_1..s_4 (eq. 9 in both directions; C1 across element edges).
///
/// Strain energy (eqs. 11-14), exact for large rotations:
///   U = int ( 1/2 eps^T A eps + 1/2 kappa^T D kappa ) dp1 dp2,
///   eps = (eps_11, eps_22, eps_12),  eps_ij = (r_i . r_j - delta_ij) / 2,
///   kappa = (kappa_11, kappa_22, kappa_12),  kappa_ij = r_ij . n / |n|^3,  n = r_1 x r_2,
///   A = [[A11, A12, 0], [A12, A22, 0], [0, 0, 4 A66]]   A11 = 12 D11 / h^2, A12 = nu21 A11, A66 = E12 h,
///   D = [[D11, D1122, 0], [D1122, D22, 0], [0, 0, 2 D12]], D11 = E11 h^3 / (12 (1 - nu12 nu21)),
///       D22 likewise, D12 = E12 h^3 / 6, D1122 = (D11 nu21 + D22 nu12) / 2.
/// (For an isotropic plate: A = E h / (1 - nu^2) [[1, nu, 0], [nu, 1, 0], [0, 0, 2 (1 - nu)]] and
/// U^kappa = D/2 (k11^2 + k22^2 + 2 nu k11 k22 + 2 (1 - nu) k12^2), D = E h^3 / (12 (1 - nu^2)).)
/// Forces Q^e = dU/de [N, N m, N m^2], tangent stiffness K = dQ^e/de, both analytic; the mass matrix
/// M = mu int S^T S dp (mu = rho h) and gravity Q^g = mu int S^T g dp are constant tensor products of
/// the beam's (section 6.2). Templated on the scalar T of e; every parameter is a double.
class PlateElement {
 public:
  /// Rows S, S_1, S_2, S_11, S_22, S_12 of the 16 shape functions at one point [1, 1/m, 1/m^2].
  using Shape = Eigen::Matrix<double, 6, 16>;

  PlateElement(double a_m, double b_m, double h_m, double density_kg_m3, const PlateMaterial& material,
               PlateIntegration integration = {})
      : a_(a_m), b_(b_m), h_(h_m), mu_(density_kg_m3 * h_m), integration_(integration) {
    if (!(a_ > 0.0 && b_ > 0.0 && h_ > 0.0 && density_kg_m3 > 0.0))
      throw std::invalid_argument("plate element: sizes and density must be positive");
    material.validate();
    const double nu21 = material.nu21(), den = 1.0 - material.nu12 * nu21, h3 = h_ * h_ * h_;
    const double D11 = material.E11_pa * h3 / (12.0 * den), D22 = material.E22_pa * h3 / (12.0 * den);
    const double D12 = material.E12_pa * h3 / 6.0, D1122 = 0.5 * (D11 * nu21 + D22 * material.nu12);
    bend_ << D11, D1122, 0, D1122, D22, 0, 0, 0, 2.0 * D12;
    memb_ = (12.0 / (h_ * h_)) * bend_;
    memb_(2, 2) = 4.0 * material.E12_pa * h_;
    setup_membrane();
    const GaussRule gb = GaussRule::points(integration.bending_points);
    for (int i = 0; i < gb.n; ++i)
      for (int j = 0; j < gb.n; ++j) bending_.push_back({shape(gb.xi[i], gb.xi[j]), a_ * b_ * gb.weight[i] * gb.weight[j]});
    setup_stacked();
    // Mass matrix and gravity as tensor products of the beam's integrals of s_k s_k' and s_k.
    const Eigen::Matrix4d m1 = beam_mass(a_), m2 = beam_mass(b_);
    const Eigen::Vector4d w1(a_ / 2, a_ * a_ / 12, a_ / 2, -a_ * a_ / 12), w2(b_ / 2, b_ * b_ / 12, b_ / 2, -b_ * b_ / 12);
    mass_.setZero();
    for (int m = 0; m < 16; ++m) {
      const int k = index_p1(m), l = index_p2(m);
      gravity_weight_[m] = mu_ * w1[k] * w2[l];
      for (int n = 0; n < 16; ++n)
        mass_.block<3, 3>(3 * m, 3 * n) = (mu_ * m1(k, index_p1(n)) * m2(l, index_p2(n))) * Eigen::Matrix3d::Identity();
    }
  }

  double length() const { return a_; }
  double width() const { return b_; }
  double thickness() const { return h_; }
  double mass_per_area() const { return mu_; }
  const PlateIntegration& integration() const { return integration_; }
  /// The membrane stiffness A [N/m] and the bending stiffness D [N m] of the energy above.
  const Eigen::Matrix3d& membrane_stiffness() const { return memb_; }
  const Eigen::Matrix3d& bending_stiffness() const { return bend_; }

  /// Beam index k (0..3 for s_1..s_4) in p1 and l in p2 of shape vector m.
  static int index_p1(int m) { return 2 * ((m / 4) & 1) + ((m % 4) & 1); }
  static int index_p2(int m) { return 2 * ((m / 4) >> 1) + ((m % 4) >> 1); }

  /// The shape functions and their derivatives at (xi, eta) = (p1 / a, p2 / b) in [0, 1]^2.
  Shape shape(double xi, double eta) const {
    const HermiteShape h1 = HermiteShape::at(xi, a_), h2 = HermiteShape::at(eta, b_);
    Shape s;
    for (int m = 0; m < 16; ++m) {
      const int k = index_p1(m), l = index_p2(m);
      s(0, m) = h1.s[k] * h2.s[l];
      s(1, m) = h1.ds[k] * h2.s[l];
      s(2, m) = h1.s[k] * h2.ds[l];
      s(3, m) = h1.d2s[k] * h2.s[l];
      s(4, m) = h1.s[k] * h2.d2s[l];
      s(5, m) = h1.ds[k] * h2.ds[l];
    }
    return s;
  }

  /// M [kg, kg m, kg m^2 blocks], constant.
  const Eigen::Matrix<double, 48, 48>& mass_matrix() const { return mass_; }
  /// Q^g for the gravitational acceleration g [m/s^2].
  Vector48<double> gravity_forces(const Eigen::Vector3d& g) const {
    Vector48<double> q;
    for (int m = 0; m < 16; ++m) q.segment<3>(3 * m) = gravity_weight_[m] * g;
    return q;
  }

  /// Row `row` of the shape matrix applied to e: r, r_1, r_2, r_11, r_22 or r_12 at a point.
  template <typename T>
  static Vec3<T> combine(const Shape& s, int row, const Vector48<T>& e) {
    Vec3<T> r = Vec3<T>::Zero();
    for (int m = 0; m < 16; ++m)
      for (int c = 0; c < 3; ++c) r[c] += s(row, m) * e[3 * m + c];
    return r;
  }
  template <typename T>
  Vec3<T> position(const Vector48<T>& e, double xi, double eta) const {
    return combine(shape(xi, eta), 0, e);
  }

  /// (eps_11, eps_22, eps_12) at (xi, eta).
  template <typename T>
  Vec3<T> membrane_strains(const Vector48<T>& e, double xi, double eta) const {
    const Shape s = shape(xi, eta);
    const Vec3<T> r1 = combine(s, 1, e), r2 = combine(s, 2, e);
    return Vec3<T>(0.5 * (r1.squaredNorm() - 1.0), 0.5 * (r2.squaredNorm() - 1.0), 0.5 * r1.dot(r2));
  }
  /// (kappa_11, kappa_22, kappa_12) at (xi, eta) [1/m].
  template <typename T>
  Vec3<T> curvatures(const Vector48<T>& e, double xi, double eta) const {
    using std::sqrt;
    const Shape s = shape(xi, eta);
    const Vec3<T> n = cross(combine(s, 1, e), combine(s, 2, e));
    const T nn = n.squaredNorm(), inv3 = 1.0 / (nn * sqrt(nn));
    return Vec3<T>(combine(s, 3, e).dot(n) * inv3, combine(s, 4, e).dot(n) * inv3, combine(s, 5, e).dot(n) * inv3);
  }

  /// The membrane strains the energy sees: eps_11, eps_22, eps_12 at their sample points.
  template <typename T>
  VectorX<T> membrane_samples(const Vector48<T>& e) const {
    VectorX<T> z(static_cast<int>(samples_.size()));
    for (size_t i = 0; i < samples_.size(); ++i)
      z[static_cast<int>(i)] = sample_strain(samples_[i].kind, combine(samples_[i].s, 0, e), combine(samples_[i].s, 1, e));
    return z;
  }

  /// max |eps| over the membrane strains the energy sees (membrane_samples without allocating) [-].
  double max_abs_membrane_sample(const Vector48<double>& e) const {
    const Eigen::Matrix<double, 16, 3> E = Eigen::Map<const Eigen::Matrix<double, 3, 16>>(e.data()).transpose();
    const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxSamples, 3> R1 = ms1_.lazyProduct(E), R2 = ms2_.lazyProduct(E);
    double m = 0.0;
    for (int i = 0; i < R1.rows(); ++i)
      m = std::max(m, std::abs(sample_strain<double>(samples_[i].kind, R1.row(i).transpose(), R2.row(i).transpose())));
    return m;
  }

  /// U [J].
  template <typename T>
  T strain_energy(const Vector48<T>& e) const {
    T u(0.0);
    {
      const VectorX<T> z = membrane_samples(e);
      for (int i = 0; i < z.size(); ++i)
        for (int j = 0; j < z.size(); ++j) u += 0.5 * membrane_energy_(i, j) * z[i] * z[j];
    }
    for (const Point& g : bending_) {
      using std::sqrt;
      const Vec3<T> n = cross(combine(g.s, 1, e), combine(g.s, 2, e));
      const T nn = n.squaredNorm(), inv3 = 1.0 / (nn * sqrt(nn));
      const Vec3<T> k(combine(g.s, 3, e).dot(n) * inv3, combine(g.s, 4, e).dot(n) * inv3,
                      combine(g.s, 5, e).dot(n) * inv3);
      u += 0.5 * g.w * quadratic(bend_, k);
    }
    return u;
  }

  /// Q^e = dU/de into *forces; K = dQ^e/de (48 x 48) into *stiffness when it is not null.
  template <typename T>
  void elastic_forces(const Vector48<T>& e, Vector48<T>* forces, MatrixXT<T>* stiffness) const {
    if constexpr (kIsPlainScalar<T>) {
      elastic_forces_double(e, forces, stiffness);
      return;
    }
    using std::sqrt;
    using M3 = Eigen::Matrix<T, 3, 3>;
    using V3 = Vec3<T>;
    forces->setZero();
    if (stiffness) stiffness->setZero(48, 48);
    // Membrane part: psi = 1/2 z^T Qm z over the strain samples z (see PlateIntegration).
    {
      const int ns = static_cast<int>(samples_.size());
      VectorX<T> z(ns);
      std::vector<Vec3<T>> r1(ns), r2(ns);
      for (int i = 0; i < ns; ++i) {
        r1[i] = combine(samples_[i].s, 0, e);
        r2[i] = combine(samples_[i].s, 1, e);
        z[i] = sample_strain(samples_[i].kind, r1[i], r2[i]);
      }
      VectorX<T> sz(ns);  // d psi / d z
      for (int i = 0; i < ns; ++i) {
        T v(0.0);
        for (int j = 0; j < ns; ++j) v += membrane_energy_(i, j) * z[j];
        sz[i] = v;
      }
      // d z_i / d e_m: eps_11 -> S1_m r_1, eps_22 -> S2_m r_2, eps_12 -> (S1_m r_2 + S2_m r_1) / 2.
      Eigen::Matrix<T, Eigen::Dynamic, 48> G(ns, 48);
      for (int i = 0; i < ns; ++i) {
        const Sample& p = samples_[i];
        for (int m = 0; m < 16; ++m)
          for (int c = 0; c < 3; ++c) {
            const double c1 = p.s(0, m), c2 = p.s(1, m);
            G(i, 3 * m + c) = p.kind == 0 ? c1 * r1[i][c] : (p.kind == 1 ? c2 * r2[i][c] : 0.5 * (c1 * r2[i][c] + c2 * r1[i][c]));
          }
      }
      for (int k = 0; k < 48; ++k) {
        T v(0.0);
        for (int i = 0; i < ns; ++i) v += sz[i] * G(i, k);
        (*forces)[k] += v;
      }
      if (stiffness) {
        // K = G^T Qm G + sum_i (Qm z)_i d2 z_i, d2 z_i = (S1^T S1, S2^T S2 or (S1^T S2 + S2^T S1)/2) x I3.
        Eigen::Matrix<T, Eigen::Dynamic, 48> QG(ns, 48);
        for (int i = 0; i < ns; ++i)
          for (int k = 0; k < 48; ++k) {
            T v(0.0);
            for (int j = 0; j < ns; ++j) v += membrane_energy_(i, j) * G(j, k);
            QG(i, k) = v;
          }
        stiffness->noalias() += G.transpose() * QG;
        Eigen::Matrix<T, 16, 16> Hs = Eigen::Matrix<T, 16, 16>::Zero();
        for (int i = 0; i < ns; ++i) {
          const Sample& p = samples_[i];
          for (int m = 0; m < 16; ++m)
            for (int n = 0; n < 16; ++n) {
              const double c = p.kind == 0 ? p.s(0, m) * p.s(0, n)
                                           : (p.kind == 1 ? p.s(1, m) * p.s(1, n)
                                                          : 0.5 * (p.s(0, m) * p.s(1, n) + p.s(1, m) * p.s(0, n)));
              if (c != 0.0) Hs(m, n) += c * sz[i];
            }
        }
        for (int m = 0; m < 16; ++m)
          for (int n = 0; n < 16; ++n)
            for (int c = 0; c < 3; ++c) (*stiffness)(3 * m + c, 3 * n + c) += Hs(m, n);
      }
    }
    // Bending part: psi(x), x = (r_1, r_2, r_11, r_22, r_12) in R^15, kappa_c = b_c . n / |n|^3.
    for (const Point& g : bending_) {
      V3 x[5];
      for (int k = 0; k < 5; ++k) x[k] = combine(g.s, 1 + k, e);
      const V3& r1 = x[0];
      const V3& r2 = x[1];
      const V3 n = cross(r1, r2);
      const T nn = n.squaredNorm(), inv3 = 1.0 / (nn * sqrt(nn)), inv5 = inv3 / nn;
      V3 kappa, Mv;
      for (int c = 0; c < 3; ++c) kappa[c] = x[2 + c].dot(n) * inv3;
      for (int i = 0; i < 3; ++i) Mv[i] = g.w * (bend_(i, 0) * kappa[0] + bend_(i, 1) * kappa[1] + bend_(i, 2) * kappa[2]);
      // d kappa_c / dx: r_1 -> r_2 x phi_c, r_2 -> phi_c x r_1, b_c -> n / |n|^3, with
      // phi_c = d kappa_c / dn = b_c / |n|^3 - 3 kappa_c n / |n|^2.
      Eigen::Matrix<T, 15, 3> G = Eigen::Matrix<T, 15, 3>::Zero();
      for (int c = 0; c < 3; ++c) {
        const V3 phi = inv3 * x[2 + c] - (3.0 * kappa[c] / nn) * n;
        G.template block<3, 1>(0, c) = cross(r2, phi);
        G.template block<3, 1>(3, c) = cross(phi, r1);
        G.template block<3, 1>(6 + 3 * c, c) = inv3 * n;
      }
      const Eigen::Matrix<T, 15, 1> grad = G * Mv;
      scatter_forces<T, 5>(g.s, 1, grad, forces);
      if (stiffness) {
        Eigen::Matrix<T, 15, 3> GD;
        for (int i = 0; i < 15; ++i)
          for (int j = 0; j < 3; ++j) GD(i, j) = g.w * (G(i, 0) * bend_(0, j) + G(i, 1) * bend_(1, j) + G(i, 2) * bend_(2, j));
        Eigen::Matrix<T, 15, 15> H = GD * G.transpose();
        // sum_c M_c d2 kappa_c: with B = sum_c M_c b_c, s = B . n,
        //   d2/dn2 = -3 (B n^T + n B^T) / |n|^5 - 3 s I / |n|^5 + 15 s n n^T / |n|^7,
        //   d/dn = B / |n|^3 - 3 s n / |n|^5,  d2/db_c dn = M_c (I / |n|^3 - 3 n n^T / |n|^5),
        // and n = r_1 x r_2: dn/dr_1 = -[r_2]x, dn/dr_2 = [r_1]x, d2(g . n)/dr_1 dr_2 = -[g]x.
        const V3 B = Mv[0] * x[2] + Mv[1] * x[3] + Mv[2] * x[4];
        const T s = B.dot(n), inv7 = inv5 / nn;
        M3 Phi = (-3.0 * inv5) * (B * n.transpose() + n * B.transpose()) + (15.0 * s * inv7) * (n * n.transpose());
        Phi.diagonal().array() -= 3.0 * s * inv5;
        const V3 gn = inv3 * B - (3.0 * s * inv5) * n;
        M3 P = (-3.0 * inv5) * (n * n.transpose());
        P.diagonal().array() += inv3;
        const M3 D1 = -skew(r2), D2 = skew(r1);
        const M3 PD1 = P * D1, PD2 = P * D2;
        H.template block<3, 3>(0, 0) += D1.transpose() * Phi * D1;
        H.template block<3, 3>(3, 3) += D2.transpose() * Phi * D2;
        const M3 h12 = D1.transpose() * Phi * D2 - skew(gn);
        H.template block<3, 3>(0, 3) += h12;
        H.template block<3, 3>(3, 0) += h12.transpose();
        for (int c = 0; c < 3; ++c) {
          const M3 hb1 = Mv[c] * PD1, hb2 = Mv[c] * PD2;
          H.template block<3, 3>(6 + 3 * c, 0) += hb1;
          H.template block<3, 3>(0, 6 + 3 * c) += hb1.transpose();
          H.template block<3, 3>(6 + 3 * c, 3) += hb2;
          H.template block<3, 3>(3, 6 + 3 * c) += hb2.transpose();
        }
        scatter_stiffness<T, 5>(g.s, 1, H, stiffness);
      }
    }
  }

  template <typename T>
  static Vec3<T> cross(const Vec3<T>& u, const Vec3<T>& v) {
    return Vec3<T>(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
  }
  /// [u]x, the matrix of u x (.).
  template <typename T>
  static Eigen::Matrix<T, 3, 3> skew(const Vec3<T>& u) {
    Eigen::Matrix<T, 3, 3> m;
    m << T(0.0), -u[2], u[1], u[2], T(0.0), -u[0], -u[1], u[0], T(0.0);
    return m;
  }

 private:
  struct Point {
    Shape s;
    double w;  // Gauss weight times the element area [m^2]
  };
  struct Sample {
    Eigen::Matrix<double, 2, 16> s;  // rows S_1, S_2 at the sample point
    int kind;                        // 0: eps_11, 1: eps_22, 2: eps_12
  };
  template <typename T>
  static T sample_strain(int kind, const Vec3<T>& r1, const Vec3<T>& r2) {
    return kind == 0 ? 0.5 * (r1.squaredNorm() - 1.0) : (kind == 1 ? 0.5 * (r2.squaredNorm() - 1.0) : 0.5 * r1.dot(r2));
  }
  template <typename T>
  static Vec3<T> combine(const Eigen::Matrix<double, 2, 16>& s, int row, const Vector48<T>& e) {
    Vec3<T> r = Vec3<T>::Zero();
    for (int m = 0; m < 16; ++m)
      for (int c = 0; c < 3; ++c) r[c] += s(row, m) * e[3 * m + c];
    return r;
  }
  // The 1-D Lagrange polynomials through the points of g, at x.
  static std::array<double, 5> lagrange(const GaussRule& g, double x) {
    std::array<double, 5> l{};
    for (int i = 0; i < g.n; ++i) {
      l[i] = 1.0;
      for (int j = 0; j < g.n; ++j)
        if (j != i) l[i] *= (x - g.xi[j]) / (g.xi[i] - g.xi[j]);
    }
    return l;
  }
  // Sample points of eps_11, eps_22, eps_12 and the matrix Qm of 1/2 int eps^T A eps in them.
  void setup_membrane() {
    const GaussRule ga = GaussRule::points(integration_.membrane_along);
    const GaussRule gc = GaussRule::points(integration_.membrane_across);
    const GaussRule gs = GaussRule::points(integration_.shear_points);
    const double area = a_ * b_;
    std::vector<double> w;
    auto add = [&](const GaussRule& g1, const GaussRule& g2, int kind) {
      for (int j = 0; j < g2.n; ++j)
        for (int i = 0; i < g1.n; ++i) {
          samples_.push_back({shape(g1.xi[i], g2.xi[j]).middleRows<2>(1), kind});
          w.push_back(area * g1.weight[i] * g2.weight[j]);
        }
    };
    add(ga, gc, 0);
    add(gc, ga, 1);
    add(gs, gs, 2);
    const int n11 = ga.n * gc.n, ns = static_cast<int>(samples_.size());
    membrane_energy_.setZero(ns, ns);
    for (int i = 0; i < ns; ++i) membrane_energy_(i, i) = memb_(samples_[i].kind, samples_[i].kind) * w[i];
    // Cross term A12 int eps11~ eps22~: exact with ceil((na + nc - 1) / 2) points per direction.
    const GaussRule gx = GaussRule::points(std::min(5, (ga.n + gc.n) / 2));
    for (int p = 0; p < gx.n; ++p)
      for (int q = 0; q < gx.n; ++q) {
        const double wx = area * gx.weight[p] * gx.weight[q];
        const std::array<double, 5> la1 = lagrange(ga, gx.xi[p]), lc2 = lagrange(gc, gx.xi[q]);
        const std::array<double, 5> lc1 = lagrange(gc, gx.xi[p]), la2 = lagrange(ga, gx.xi[q]);
        for (int j1 = 0; j1 < gc.n; ++j1)
          for (int i1 = 0; i1 < ga.n; ++i1)
            for (int j2 = 0; j2 < ga.n; ++j2)
              for (int i2 = 0; i2 < gc.n; ++i2) {
                const int s11 = j1 * ga.n + i1, s22 = n11 + j2 * gc.n + i2;
                const double v = memb_(0, 1) * wx * la1[i1] * lc2[j1] * lc1[i2] * la2[j2];
                membrane_energy_(s11, s22) += v;
                membrane_energy_(s22, s11) += v;
              }
      }
  }

  static Eigen::Matrix4d beam_mass(double l) {
    Eigen::Matrix4d m;  // int_0^l s_i s_j dx of the Hermite beam
    m << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156, -22 * l, -13 * l,
        -3 * l * l, -22 * l, 4 * l * l;
    return m * (l / 420.0);
  }
  template <typename T>
  static T quadratic(const Eigen::Matrix3d& A, const Vec3<T>& x) {
    T q(0.0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) q += A(i, j) * x[i] * x[j];
    return q;
  }
  /// forces_m += sum_k s(row0 + k, m) grad_k for the K variables x_k = sum_m s(row0 + k, m) e_m.
  template <typename T, int K>
  static void scatter_forces(const Shape& s, int row0, const Eigen::Matrix<T, 3 * K, 1>& grad, Vector48<T>* f) {
    for (int m = 0; m < 16; ++m)
      for (int k = 0; k < K; ++k) {
        const double c = s(row0 + k, m);
        for (int i = 0; i < 3; ++i) (*f)[3 * m + i] += c * grad[3 * k + i];
      }
  }
  /// K_(3m+c, 3n+d) += sum_ab s(a, m) H(3a+c, 3b+d) s(b, n): the Hessian in x pulled back to e.
  template <typename T, int K>
  static void scatter_stiffness(const Shape& s, int row0, const Eigen::Matrix<T, 3 * K, 3 * K>& H, MatrixXT<T>* out) {
    const Eigen::Matrix<double, K, 16> C = s.template block<K, 16>(row0, 0);
    if constexpr (kIsPlainScalar<T>) {
      // Fixed-size products per component pair (c, d), the upper pairs only (H is symmetric).
      for (int c = 0; c < 3; ++c)
        for (int d = c; d < 3; ++d) {
          Eigen::Matrix<double, K, K> Hcd;
          for (int a = 0; a < K; ++a)
            for (int b = 0; b < K; ++b) Hcd(a, b) = H(3 * a + c, 3 * b + d);
          const Eigen::Matrix<double, K, 16> HC = Hcd * C;
          const Eigen::Matrix<double, 16, 16> Kcd = C.transpose() * HC;
          for (int n = 0; n < 16; ++n)
            for (int m = 0; m < 16; ++m) {
              (*out)(3 * m + c, 3 * n + d) += Kcd(m, n);
              if (d != c) (*out)(3 * n + d, 3 * m + c) += Kcd(m, n);
            }
        }
      return;
    }
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) {
        Eigen::Matrix<T, K, 16> tmp;  // tmp(a, n) = sum_b H(3a+c, 3b+d) C(b, n)
        for (int a = 0; a < K; ++a)
          for (int n = 0; n < 16; ++n) {
            T v(0.0);
            for (int b = 0; b < K; ++b) v += H(3 * a + c, 3 * b + d) * C(b, n);
            tmp(a, n) = v;
          }
        for (int m = 0; m < 16; ++m)
          for (int n = 0; n < 16; ++n) {
            T v(0.0);
            for (int a = 0; a < K; ++a) v += C(a, m) * tmp(a, n);
            (*out)(3 * m + c, 3 * n + d) += v;
          }
      }
  }

  // The double path of elastic_forces, on stacked shape matrices (no heap allocation): the element's
  // coordinates as E (16 x 3, E(m, c) = e[3m + c]), every sample's and Gauss point's r_i = S_i E in one
  // product each, and the tangent assembled component-major (index 16 c + m), block (d, c), d >= c,
  // as Ctot^T Y with Y = blockdiag(H_dc at each point) Ctot, the membrane part as F^T F with
  // F = U G (Qm = U^T U); the lower triangle is mirrored into the dof-major output.
  static constexpr int kMaxSamples = 75, kMaxBendingRows = 125;
  using SampleMatrix = Eigen::Matrix<double, Eigen::Dynamic, 16, 0, kMaxSamples, 16>;
  using BendingMatrix = Eigen::Matrix<double, Eigen::Dynamic, 16, 0, kMaxBendingRows, 16>;
  void setup_stacked() {
    const int ns = static_cast<int>(samples_.size()), ng = static_cast<int>(bending_.size());
    ms1_.resize(ns, 16);
    ms2_.resize(ns, 16);
    ms1t_.resize(16, ns);
    ms2t_.resize(16, ns);
    for (int i = 0; i < ns; ++i) {
      ms1_.row(i) = samples_[i].s.row(0);
      ms2_.row(i) = samples_[i].s.row(1);
      ms1t_.col(i) = samples_[i].s.row(0).transpose();
      ms2t_.col(i) = samples_[i].s.row(1).transpose();
    }
    bend_c_.resize(5 * ng, 16);
    for (int g = 0; g < ng; ++g) bend_c_.middleRows<5>(5 * g) = bending_[g].s.middleRows<5>(1);
    const Eigen::LLT<Eigen::MatrixXd> llt(membrane_energy_);
    membrane_chol_ok_ = llt.info() == Eigen::Success;
    if (membrane_chol_ok_) membrane_u_ = llt.matrixU();
  }
  void elastic_forces_double(const Vector48<double>& e, Vector48<double>* forces, MatrixXT<double>* stiffness) const {
    if (!stiffness) {
      split_forces(e, forces, nullptr, nullptr);
      return;
    }
    Matrix48 K;
    split_forces(e, forces, &K, &K);
    *stiffness = K;
  }

 public:
  using Matrix48 = Eigen::Matrix<double, 48, 48>;
  /// The double path in parts: forces Q^e (when not null) and the membrane and bending parts of
  /// K = K_membrane + K_bending (each when not null; the same matrix for both gives their sum).
  /// The plate's bending tangent changes slowly (it scales with h^3, the membrane's with h), so an
  /// integrator may keep it from an earlier step and refresh only the membrane part.
  void split_forces(const Vector48<double>& e, Vector48<double>* forces, Matrix48* membrane_stiffness,
                    Matrix48* bending_stiffness) const {
    using V3 = Eigen::Vector3d;
    using M3 = Eigen::Matrix3d;
    const Eigen::Matrix<double, 16, 3> E = Eigen::Map<const Eigen::Matrix<double, 3, 16>>(e.data()).transpose();
    const int ns = static_cast<int>(samples_.size()), ng = static_cast<int>(bending_.size());
    Eigen::Matrix<double, 48, 1> f;  // component-major forces
    Matrix48 K;                        // component-major tangent, lower triangle
    const bool km = membrane_stiffness != nullptr, kb = bending_stiffness != nullptr;
    const bool same = membrane_stiffness == bending_stiffness;
    const bool stiffness = km || kb;
    if (stiffness) K.setZero();
    // Membrane.
    {
      using SampleVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSamples, 1>;
      using Sample3 = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxSamples, 3>;
      // Products with 3 columns: coefficient-based (lazyProduct), faster than GEMM's packing here.
      const Sample3 R1 = ms1_.lazyProduct(E), R2 = ms2_.lazyProduct(E);
      SampleVec z(ns);
      for (int i = 0; i < ns; ++i) z[i] = sample_strain<double>(samples_[i].kind, R1.row(i).transpose(), R2.row(i).transpose());
      const SampleVec sz = membrane_energy_ * z;
      // Gt(16 c + m, i) = d z_i / d e_(3m + c) = alpha_ic S1_im + beta_ic S2_im (G transposed: its
      // columns are contiguous).
      Eigen::Matrix<double, 48, Eigen::Dynamic, 0, 48, kMaxSamples> Gt(48, ns);
      for (int i = 0; i < ns; ++i) {
        const int kind = samples_[i].kind;
        for (int c = 0; c < 3; ++c) {
          auto g = Gt.col(i).segment<16>(16 * c);
          if (kind == 0) {
            g = R1(i, c) * ms1t_.col(i);
          } else if (kind == 1) {
            g = R2(i, c) * ms2t_.col(i);
          } else {
            g = (0.5 * R2(i, c)) * ms1t_.col(i) + (0.5 * R1(i, c)) * ms2t_.col(i);
          }
        }
      }
      if (forces) f.noalias() = Gt * sz;
      if (km) {
        if (membrane_chol_ok_) {
          // G^T Qm G = (U G)^T (U G) with Qm = U^T U.
          const Eigen::Matrix<double, 48, Eigen::Dynamic, 0, 48, kMaxSamples> Ft =
              Gt * membrane_u_.transpose().triangularView<Eigen::Lower>();
          K.selfadjointView<Eigen::Lower>().rankUpdate(Ft);
        } else {
          const Eigen::Matrix<double, 48, Eigen::Dynamic, 0, 48, kMaxSamples> QGt = Gt * membrane_energy_;
          K.noalias() += QGt * Gt.transpose();
        }
        // sum_i sz_i d2 z_i on the three diagonal blocks: Hs = X + X^T, X = S1^T W1 + S2^T W2 with
        // W1 = sz/2 S1 (eps_11), sz/2 S2 (eps_12); W2 = sz/2 S2 (eps_22) row by row.
        Eigen::Matrix<double, 16, Eigen::Dynamic, 0, 16, kMaxSamples> W1t(16, ns), W2t(16, ns);
        for (int i = 0; i < ns; ++i) {
          const int kind = samples_[i].kind;
          const double h = 0.5 * sz[i];
          if (kind == 0) {
            W1t.col(i) = h * ms1t_.col(i);
            W2t.col(i).setZero();
          } else if (kind == 1) {
            W1t.col(i).setZero();
            W2t.col(i) = h * ms2t_.col(i);
          } else {
            W1t.col(i) = h * ms2t_.col(i);
            W2t.col(i).setZero();
          }
        }
        Eigen::Matrix<double, 16, 16> X;
        X.noalias() = ms1t_ * W1t.transpose();
        X.noalias() += ms2t_ * W2t.transpose();
        const Eigen::Matrix<double, 16, 16> Hs = X + X.transpose();
        for (int c = 0; c < 3; ++c) K.block<16, 16>(16 * c, 16 * c) += Hs;
      }
    }
    if (km && !same) {
      to_dof_major(K, membrane_stiffness);
      K.setZero();
    }
    if (!forces && !kb) return;
    // Bending: x = (r_1, r_2, r_11, r_22, r_12) at every point at once.
    const Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxBendingRows, 3> X = bend_c_.lazyProduct(E);  // row 5 g + k: x_k at point g
    Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxBendingRows, 3> grad(5 * ng, 3);
    std::array<BendingMatrix, 6> Y;  // pairs (d, c), d >= c: (0,0) (1,0) (2,0) (1,1) (2,1) (2,2)
    static constexpr int kPairD[6] = {0, 1, 2, 1, 2, 2}, kPairC[6] = {0, 0, 0, 1, 1, 2};
    if (kb)
      for (BendingMatrix& y : Y) y.resize(5 * ng, 16);
    for (int g = 0; g < ng; ++g) {
      const double w = bending_[g].w;
      V3 x[5];
      for (int k = 0; k < 5; ++k) x[k] = X.row(5 * g + k).transpose();
      const V3& r1 = x[0];
      const V3& r2 = x[1];
      const V3 n = cross(r1, r2);
      const double nn = n.squaredNorm(), inv3 = 1.0 / (nn * std::sqrt(nn)), inv5 = inv3 / nn;
      V3 kappa;
      for (int c = 0; c < 3; ++c) kappa[c] = x[2 + c].dot(n) * inv3;
      const V3 Mv = w * (bend_ * kappa);
      Eigen::Matrix<double, 15, 3> Gb = Eigen::Matrix<double, 15, 3>::Zero();
      for (int c = 0; c < 3; ++c) {
        const V3 phi = inv3 * x[2 + c] - (3.0 * kappa[c] / nn) * n;
        Gb.block<3, 1>(0, c) = cross(r2, phi);
        Gb.block<3, 1>(3, c) = cross(phi, r1);
        Gb.block<3, 1>(6 + 3 * c, c) = inv3 * n;
      }
      const Eigen::Matrix<double, 15, 1> gr = Gb * Mv;
      for (int k = 0; k < 5; ++k) grad.row(5 * g + k) = gr.segment<3>(3 * k).transpose();
      if (!kb) continue;
      Eigen::Matrix<double, 15, 15> H = (Gb * (w * bend_)) * Gb.transpose();
      const V3 B = Mv[0] * x[2] + Mv[1] * x[3] + Mv[2] * x[4];
      const double s = B.dot(n), inv7 = inv5 / nn;
      M3 Phi = (-3.0 * inv5) * (B * n.transpose() + n * B.transpose()) + (15.0 * s * inv7) * (n * n.transpose());
      Phi.diagonal().array() -= 3.0 * s * inv5;
      const V3 gn = inv3 * B - (3.0 * s * inv5) * n;
      M3 P = (-3.0 * inv5) * (n * n.transpose());
      P.diagonal().array() += inv3;
      const M3 D1 = -skew(r2), D2 = skew(r1);
      const M3 PD1 = P * D1, PD2 = P * D2;
      H.block<3, 3>(0, 0) += D1.transpose() * Phi * D1;
      H.block<3, 3>(3, 3) += D2.transpose() * Phi * D2;
      const M3 h12 = D1.transpose() * Phi * D2 - skew(gn);
      H.block<3, 3>(0, 3) += h12;
      H.block<3, 3>(3, 0) += h12.transpose();
      for (int c = 0; c < 3; ++c) {
        const M3 hb1 = Mv[c] * PD1, hb2 = Mv[c] * PD2;
        H.block<3, 3>(6 + 3 * c, 0) += hb1;
        H.block<3, 3>(0, 6 + 3 * c) += hb1.transpose();
        H.block<3, 3>(6 + 3 * c, 3) += hb2;
        H.block<3, 3>(3, 6 + 3 * c) += hb2.transpose();
      }
      const auto C = bend_c_.middleRows<5>(5 * g);
      for (int p = 0; p < 6; ++p) {
        Eigen::Matrix<double, 5, 5> Hdc;
        for (int a = 0; a < 5; ++a)
          for (int b = 0; b < 5; ++b) Hdc(a, b) = H(3 * a + kPairD[p], 3 * b + kPairC[p]);
        Y[p].middleRows<5>(5 * g).noalias() = Hdc * C;
      }
    }
    if (forces) {
      Eigen::Map<Eigen::Matrix<double, 16, 3>>(f.data()).noalias() += bend_c_.transpose().lazyProduct(grad);
      for (int m = 0; m < 16; ++m)
        for (int c = 0; c < 3; ++c) (*forces)[3 * m + c] = f[16 * c + m];
    }
    if (!kb) return;
    for (int p = 0; p < 6; ++p) K.block<16, 16>(16 * kPairD[p], 16 * kPairC[p]).noalias() += bend_c_.transpose() * Y[p];
    to_dof_major(K, bending_stiffness);
  }

 private:
  // The lower triangle of a component-major tangent (index 16 c + m) to the full dof-major one (3 m + c).
  static void to_dof_major(const Matrix48& K, Matrix48* out) {
    for (int j = 0; j < 48; ++j)
      for (int i = j; i < 48; ++i) {
        const int oi = 3 * (i % 16) + i / 16, oj = 3 * (j % 16) + j / 16;
        (*out)(oi, oj) = K(i, j);
        (*out)(oj, oi) = K(i, j);
      }
  }

  double a_, b_, h_, mu_;
  PlateIntegration integration_;
  SampleMatrix ms1_, ms2_;
  Eigen::Matrix<double, 16, Eigen::Dynamic, 0, 16, kMaxSamples> ms1t_, ms2t_;
  BendingMatrix bend_c_;
  Eigen::MatrixXd membrane_u_;
  bool membrane_chol_ok_ = false;
  Eigen::Matrix3d memb_, bend_;
  std::vector<Point> bending_;
  std::vector<Sample> samples_;
  Eigen::MatrixXd membrane_energy_;
  Eigen::Matrix<double, 48, 48> mass_;
  std::array<double, 16> gravity_weight_{};
};

}  // namespace flexid::ancf
