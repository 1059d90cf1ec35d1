// The 48-dof ANCF beam x beam Kirchhoff plate element of the paper's section 6 (Dmitrochenko 2001):
// bicubic Hermite interpolation of the mid-surface, nonlinear membrane strains and curvatures.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/gauss.h"
#include "flexid/ancf/plate_material.h"
#include "flexid/ancf/scalar.h"

namespace flexid::ancf {

template <typename T>
using Vector48 = Eigen::Matrix<T, 48, 1>;
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using MatrixXT = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

/// How the two parts of the strain energy are integrated. Bending: n x n Gauss points. Membrane:
/// assumed strains (reduced integration done per component): eps_11 is replaced by its interpolant
/// through a grid of `membrane_along` Gauss points along p1 x `membrane_across` along p2, eps_22 by
/// the transposed grid, eps_12 by an n x n grid of `shear_points`, and 1/2 int eps^T A eps of these
/// interpolants is integrated exactly (it is positive definite, so no spurious zero-energy modes).
/// A thin plate bent into a curved shape has small but spurious membrane strains in the bicubic
/// interpolation, and a stiffness E h against the bending stiffness E h^3 / 12 makes them lock the
/// element; the linear-in-p1 eps_11 (2 points along, as in the beam) removes that for bending along
/// the length (the Sze strip in docs/ancf.md shows the locking of full 4 x 4 integration). Uniform 2 x 2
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
/// The kernels are in plate_element*.cc, compiled for the scalars of scalar_types.h.
class PlateElement {
 public:
  /// Rows S, S_1, S_2, S_11, S_22, S_12 of the 16 shape functions at one point [1, 1/m, 1/m^2].
  using Shape = Eigen::Matrix<double, 6, 16>;
  using Matrix48 = Eigen::Matrix<double, 48, 48>;

  /// a, b, h [m], density [kg/m^3]; throws std::invalid_argument for a non-positive size or density
  /// or an invalid material.
  PlateElement(double a_m, double b_m, double h_m, double density_kg_m3, const PlateMaterial& material,
               PlateIntegration integration = {});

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
  Shape shape(double xi, double eta) const;

  /// M [kg, kg m, kg m^2 blocks], constant.
  const Matrix48& mass_matrix() const { return mass_; }
  /// Q^g for the gravitational acceleration g [m/s^2].
  Vector48<double> gravity_forces(const Eigen::Vector3d& g) const;

  /// Row `row` of the shape matrix applied to e: r, r_1, r_2, r_11, r_22 or r_12 at a point.
  template <typename T>
  static Vec3<T> combine(const Shape& s, int row, const Vector48<T>& e) {
    Vec3<T> r = Vec3<T>::Zero();
    for (int m = 0; m < 16; ++m)
      for (int c = 0; c < 3; ++c) r[c] += s(row, m) * e[3 * m + c];
    return r;
  }
  /// r at (xi, eta) [m].
  template <typename T>
  Vec3<T> position(const Vector48<T>& e, double xi, double eta) const {
    return combine(shape(xi, eta), 0, e);
  }
  /// (eps_11, eps_22, eps_12) at (xi, eta).
  template <typename T>
  Vec3<T> membrane_strains(const Vector48<T>& e, double xi, double eta) const;
  /// (kappa_11, kappa_22, kappa_12) at (xi, eta) [1/m].
  template <typename T>
  Vec3<T> curvatures(const Vector48<T>& e, double xi, double eta) const;
  /// The membrane strains the energy sees: eps_11, eps_22, eps_12 at their sample points.
  template <typename T>
  VectorX<T> membrane_samples(const Vector48<T>& e) const;
  /// max |eps| over the membrane strains the energy sees (membrane_samples without allocating) [-].
  double max_abs_membrane_sample(const Vector48<double>& e) const;

  /// U [J].
  template <typename T>
  T strain_energy(const Vector48<T>& e) const;
  /// Q^e = dU/de into *forces; K = dQ^e/de (48 x 48) into *stiffness when it is not null. For
  /// double: split_forces; for a Jet: the same equations on generic matrices.
  template <typename T>
  void elastic_forces(const Vector48<T>& e, Vector48<T>* forces, MatrixXT<T>* stiffness) const;

  /// The double path in parts: forces Q^e (when not null) and the membrane and bending parts of
  /// K = K_membrane + K_bending (each when not null; the same matrix for both gives their sum).
  /// The plate's bending tangent changes slowly (it scales with h^3, the membrane's with h), so an
  /// integrator may keep it from an earlier step and refresh only the membrane part.
  void split_forces(const Vector48<double>& e, Vector48<double>* forces, Matrix48* membrane_stiffness,
                    Matrix48* bending_stiffness) const;

  /// u x v.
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

  /// Bending Gauss points: the shape rows there and the weight times the element area [m^2].
  struct Point {
    Shape s;
    double w;
  };
  /// Membrane strain samples: rows S_1, S_2 there and the strain it samples (0: eps_11, 1: eps_22, 2: eps_12).
  struct Sample {
    Eigen::Matrix<double, 2, 16> s;
    int kind;
  };

  // The double path's stacked shape matrices (plate_element_split.cc): every sample's and Gauss
  // point's rows in one matrix each, of bounded size (no heap allocation).
  static constexpr int kMaxSamples = 75, kMaxBendingRows = 125;
  using SampleMatrix = Eigen::Matrix<double, Eigen::Dynamic, 16, 0, kMaxSamples, 16>;
  using BendingMatrix = Eigen::Matrix<double, Eigen::Dynamic, 16, 0, kMaxBendingRows, 16>;
  using BendingRows = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxBendingRows, 3>;
  using SampleRows = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxSamples, 3>;

 private:
  void setup_membrane();
  void setup_stacked();
  template <typename T>
  void add_membrane_forces(const Vector48<T>& e, Vector48<T>* forces, MatrixXT<T>* stiffness) const;
  template <typename T>
  void add_bending_forces(const Vector48<T>& e, Vector48<T>* forces, MatrixXT<T>* stiffness) const;
  // The double path's membrane part into f and the component-major lower-triangle tangent K.
  void split_membrane(const Eigen::Matrix<double, 16, 3>& E, Eigen::Matrix<double, 48, 1>* f, Matrix48* K) const;
  void split_bending(const Eigen::Matrix<double, 16, 3>& E, Eigen::Matrix<double, 48, 1>* f, Matrix48* K) const;
  // r_1 and r_2 at the membrane samples (rows of ms1_ E and ms2_ E), where a strain reads them.
  void slope_samples(const Eigen::Matrix<double, 16, 3>& E, SampleRows* R1, SampleRows* R2) const;
  // bend_c_ E (r_1, r_2, r_11, r_22, r_12 at every bending point) by sum factorisation.
  BendingRows bending_rows(const Eigen::Matrix<double, 16, 3>& E) const;

  double a_, b_, h_, mu_;
  PlateIntegration integration_;
  SampleMatrix ms1_, ms2_;
  Eigen::Matrix<double, 16, Eigen::Dynamic, 0, 16, kMaxSamples> ms1t_, ms2t_;
  Eigen::Matrix<double, 16, Eigen::Dynamic, 0, 16, kMaxSamples> hess_a_, hess_b_;  // a_i, b_i of d2 z_i
  BendingMatrix bend_c_;
  std::array<Eigen::Matrix<double, Eigen::Dynamic, 4, 0, 5, 4>, 3> bend_p1_, bend_p2_;  // s, s', s'' at the abscissae
  std::vector<int> membrane_u_start_, membrane_u_index_;  // Qm = U^T U: U's nonzeros, row by row
  std::vector<double> membrane_u_value_;
  bool membrane_chol_ok_ = false;
  Eigen::Matrix3d memb_, bend_;
  std::vector<Point> bending_;
  std::vector<Sample> samples_;
  std::array<int, 3> kind_counts_{};  // samples of eps_11, eps_22, eps_12
  Eigen::MatrixXd membrane_energy_;
  Matrix48 mass_;
  std::array<double, 16> gravity_weight_{};
};

}  // namespace flexid::ancf
