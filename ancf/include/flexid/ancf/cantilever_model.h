// The constant model of a cantilever (mesh, clamp, element, tip body, mass matrix, gravity) and the
// stages of its equations of motion: elastic forces, residual, iteration matrix, energies.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/banded_matrix.h"
#include "flexid/ancf/beam_element.h"
#include "flexid/ancf/cantilever.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/scalar.h"
#include "flexid/ancf/tip_body.h"

namespace flexid::ancf {

/// Generalized coordinates: the free nodes 1..N (node 0 is clamped), each (r_x, r_y, r'_x, r'_y),
/// so q has 4 N entries [m, m, -, -] and the matrices are banded with 7 sub- and super-diagonals.
/// Equations of motion (the paper's eq. 7 with the tip body and Rayleigh damping):
///   M(q) a + Q_tip,in(q, v, a) + alpha M(q) v + beta K(q) v + s Q^e(q) = lambda (Q^g + Q^g_tip(q) + F)
/// with s = Parameters::stiffness_factor, lambda a load factor (1 in dynamics), F a tip force.
class CantileverModel {
 public:
  static constexpr int kBandwidth = 7;
  using Matrix = BandedMatrix;
  using Solver = BandedLU;
  using Load = Eigen::Vector2d;  ///< a force on the free end [N]
  /// A state is rejected when an axial strain exceeds this: a steel beam would have yielded long
  /// before, so the integration has diverged.
  static constexpr double kMaxAxialStrain = 0.05;

  explicit CantileverModel(const CantileverSpec& spec);

  const CantileverSpec& spec() const { return spec_; }
  int num_elements() const { return spec_.elements; }
  int num_dofs() const { return 4 * spec_.elements; }
  const BeamElement& element() const { return element_; }
  const std::optional<TipBody>& tip_body() const { return tip_; }
  /// The model's parameters as doubles (E factor 1, the spec's damping, tip mass factor 1).
  Parameters<double> nominal_parameters() const;

  /// The straight, unstrained configuration along the clamp direction.
  Eigen::VectorXd straight_configuration() const;
  /// Weights of the unit-aware norm: the beam length for positions, 1 for slopes.
  const Eigen::VectorXd& coordinate_scale() const { return scale_; }

  /// Nodal coordinates of element k (0-based), the clamp's fixed ones included.
  template <typename T>
  Vector8<T> element_coordinates(const VectorX<T>& q, int k) const {
    Vector8<T> e;
    if (k == 0) {
      e.template head<4>() = clamp_.cast<T>();
    } else {
      e.template head<4>() = q.template segment<4>(4 * (k - 1));
    }
    e.template tail<4>() = q.template segment<4>(4 * k);
    return e;
  }
  /// The free end node's coordinates (r, r').
  template <typename T>
  Vector4<T> tip_coordinates(const VectorX<T>& q) const {
    return q.template tail<4>();
  }
  /// The marker point (spec.marker_offset_m in the tip frame) [m].
  template <typename T>
  Vector2<T> marker_position(const VectorX<T>& q) const {
    return TipBody::point<T>(tip_coordinates(q), spec_.marker_offset_m);
  }
  template <typename T>
  Vector2<T> marker_velocity(const VectorX<T>& q, const VectorX<T>& v) const {
    return TipBody::point_velocity<T>(tip_coordinates(q), v.template tail<4>(), spec_.marker_offset_m);
  }
  /// Points along the centreline, `per_element` intervals per element, root to tip.
  std::vector<Eigen::Vector2d> centreline(const Eigen::VectorXd& q, int per_element = 8) const;

  /// The beam's constant mass matrix (without the tip body).
  const BandedMatrix& beam_mass_matrix() const { return mass_; }
  /// The full mass matrix M(q), tip body included.
  BandedMatrix mass_matrix(const Eigen::VectorXd& q, double tip_mass_factor = 1.0) const;
  /// Constant beam gravity forces Q^g.
  const Eigen::VectorXd& beam_gravity_forces() const { return gravity_; }

  /// Q^e(q) for the model's E, and the tangent stiffness into *K when not null (band storage).
  template <typename T>
  void elastic_forces(const VectorX<T>& q, VectorX<T>* Q, BandedMatrix* K = nullptr) const;

  /// The residual r of the equations of motion above, for accelerations a.
  template <typename T>
  void residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                double load_factor, const Eigen::Vector2d& tip_force_n, VectorX<T>* r) const;

  /// The residual of the free motion (load factor 1, no tip force).
  template <typename T>
  void residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                VectorX<T>* r) const {
    residual(q, v, a, p, 1.0, Eigen::Vector2d::Zero(), r);
  }

  /// Empty when q is a state the model describes; otherwise what is wrong with it.
  std::string check_state(const Eigen::VectorXd& q) const;

  /// S = c_m M(q) + c_d (alpha M(q) + beta K(q)) + c_k (s K(q) - lambda dQ^g_tip/dq): the Newton
  /// matrix of the residual (the tip body's velocity-dependent tangents are left out).
  void iteration_matrix(const Eigen::VectorXd& q, double c_m, double c_d, double c_k, const Parameters<double>& p,
                        double load_factor, BandedMatrix* S) const;

  /// A band matrix of the system's shape, zeroed.
  BandedMatrix make_matrix() const { return BandedMatrix(num_dofs(), kBandwidth, kBandwidth); }

  double kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  /// Elastic plus gravitational potential energy [J] (gravity relative to the straight configuration).
  double potential_energy(const Eigen::VectorXd& q, double stiffness_factor = 1.0) const;
  /// The largest |axial strain| at the axial Gauss points.
  double max_abs_axial_strain(const Eigen::VectorXd& q) const;

 private:
  CantileverSpec spec_;
  BeamElement element_;
  std::optional<TipBody> tip_;
  Vector4<double> clamp_;
  BandedMatrix mass_;
  Eigen::VectorXd gravity_;
  Eigen::VectorXd scale_;
  Eigen::VectorXd straight_;
};

// ---------------------------------------------------------------------------------------------
template <typename T>
void CantileverModel::elastic_forces(const VectorX<T>& q, VectorX<T>* Q, BandedMatrix* K) const {
  Q->setZero(num_dofs());
  if (K) K->set_zero();
  Vector8<T> qe;
  Matrix8<T> ke;
  for (int k = 0; k < spec_.elements; ++k) {
    const Vector8<T> e = element_coordinates(q, k);
    element_.elastic_forces(e, &qe, K ? &ke : nullptr);
    const int first = k == 0 ? 4 : 0;  // the clamp's rows are not unknowns
    const int offset = 4 * (k - 1);
    for (int i = first; i < 8; ++i) {
      (*Q)[offset + i] += qe[i];
      if (K)
        for (int j = first; j < 8; ++j) (*K)(offset + i, offset + j) += value_of(ke(i, j));
    }
  }
}

template <typename T>
void CantileverModel::residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                               double load_factor, const Eigen::Vector2d& tip_force_n, VectorX<T>* r) const {
  const int n = num_dofs();
  r->setZero(n);
  // Elastic forces and, when beta is in use, the stiffness-proportional damping beta K(q) v.
  const bool stiffness_damping = !is_exactly_zero(p.beta_s);
  Vector8<T> qe;
  Matrix8<T> ke;
  for (int k = 0; k < spec_.elements; ++k) {
    const Vector8<T> e = element_coordinates(q, k);
    element_.elastic_forces(e, &qe, stiffness_damping ? &ke : nullptr);
    const int first = k == 0 ? 4 : 0;
    const int offset = 4 * (k - 1);
    Vector8<T> f = p.stiffness_factor * qe;
    if (stiffness_damping) {
      Vector8<T> ve = Vector8<T>::Zero();
      ve.template tail<4>() = v.template segment<4>(4 * k);
      if (k > 0) ve.template head<4>() = v.template segment<4>(4 * (k - 1));
      f += (p.beta_s * p.stiffness_factor) * (ke * ve);
    }
    for (int i = first; i < 8; ++i) (*r)[offset + i] += f[i];
  }
  // Beam inertia and mass-proportional damping: M (a + alpha v); gravity.
  const bool mass_damping = !is_exactly_zero(p.alpha_per_s);
  for (int j = 0; j < n; ++j) {
    const T wj = mass_damping ? T(a[j] + p.alpha_per_s * v[j]) : a[j];
    const int i0 = std::max(0, j - kBandwidth), i1 = std::min(n - 1, j + kBandwidth);
    for (int i = i0; i <= i1; ++i) {
      const double mij = mass_(i, j);
      if (mij != 0.0) (*r)[i] += mij * wj;
    }
    (*r)[j] -= load_factor * gravity_[j];
  }
  r->template tail<4>().template head<2>() -= (load_factor * tip_force_n).cast<T>();
  if (tip_) {
    const Vector4<T> qt = q.template tail<4>(), vt = v.template tail<4>(), at = a.template tail<4>();
    Vector4<T> ft = tip_->inertia_forces<T>(qt, vt, at, p.tip_mass_factor);
    if (!is_exactly_zero(p.alpha_per_s))
      ft += p.alpha_per_s * tip_->inertia_forces<T>(qt, Vector4<T>::Zero(), vt, p.tip_mass_factor);
    ft -= load_factor * tip_->gravity_forces<T>(qt, spec_.gravity_m_s2, p.tip_mass_factor);
    r->template tail<4>() += ft;
  }
}

}  // namespace flexid::ancf
