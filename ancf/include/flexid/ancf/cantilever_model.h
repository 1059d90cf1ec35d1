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
#include "flexid/ancf/frame.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/scalar.h"
#include "flexid/ancf/simulation_settings.h"
#include "flexid/ancf/tip_body.h"

namespace flexid::ancf {

/// The element tangent stiffnesses K_k(q) left by CantileverModel::residual_with_tangents for the
/// iteration matrix at the same q (the integrator's cache: one element pass instead of two).
struct BeamTangentCache {
  std::vector<Matrix8<double>> stiffness;
  Eigen::VectorXd q;
  bool valid = false;
  int max_age = 0;  ///< the integrator's setting; the beam's tangents are always those of q
  void invalidate() { valid = false; }
};

/// The element forces Q_e and tangents K_e = dQ_e/de at coordinates q* (CantileverModel::linearise):
/// a derivative-scalar residual at q*'s values takes Q_e(e) = Q_e(e*) + K_e (e - e*), exact in the
/// derivative parts, instead of the elastic forces in that scalar.
struct BeamLinearisation {
  std::vector<Vector8<double>> coordinates, forces;
  BeamTangentCache tangents;  ///< K_e at q*: the residual's, and once the iteration matrix's there
};

/// Generalized coordinates: the free nodes 1..N (node 0 is clamped), each (r_x, r_y, r'_x, r'_y),
/// so q has 4 N entries [m, m, -, -] and the matrices are banded with 7 sub- and super-diagonals.
/// Equations of motion (the paper's eq. 7 with the tip body and Rayleigh damping):
///   M(q) a + Q_tip,in(q, v, a) + alpha M(q) v + beta K(q) v + s Q^e(q) = lambda (Q^g + Q^g_tip(q) + F)
/// with s = Parameters::stiffness_factor, lambda a load factor (1 in dynamics), F a tip force.
/// A model of the structure concept (structure.h): kDim 2, the marker moves in the x-y plane.
class CantileverModel {
 public:
  static constexpr int kDim = 2;
  static constexpr const char* kName = "beam";
  static constexpr int kBandwidth = 7;
  using Spec = CantileverSpec;
  using Matrix = BandedMatrix;
  using Solver = BandedLU;
  using Load = Eigen::Vector2d;  ///< a force on the free end [N]
  using TangentCache = BeamTangentCache;
  using Linearisation = BeamLinearisation;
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
  /// The beam's solver settings: the integrator's and statics' defaults, with error control
  /// (local_error_tolerance 2e-4: above the paper case's largest estimate at 1 ms, 1.1e-4, so that a
  /// 1 ms run is never split; its 5 and 10 ms runs are split to about 1 ms where needed).
  static SimulationSettings default_simulation() {
    SimulationSettings s;
    s.integrator.local_error_tolerance = 2e-4;
    return s;
  }

  /// The straight, unstrained configuration along the clamp direction.
  Eigen::VectorXd reference_configuration() const { return straight_; }
  /// A force on the free end node [N]: the load of a static solve.
  Load tip_load(const Eigen::Vector2d& force_n) const { return force_n; }
  /// The generalized forces of a unit force on the free end node along x and along y (num_dofs x 2).
  Eigen::MatrixXd tip_force_directions() const;
  /// The tip frame at the free end node and at the marker (z = 0, w = +z).
  Frame tip_frame(const Eigen::VectorXd& q) const;
  Frame marker_frame(const Eigen::VectorXd& q) const;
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

  /// The free motion's residual (double), with the element tangent stiffnesses at q into *cache for
  /// iteration_matrix at the same q.
  void residual_with_tangents(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                              const Parameters<double>& p, BeamTangentCache* cache, Eigen::VectorXd* r) const;

  /// The element forces and tangents at q, for the residual below.
  void linearise(const Eigen::VectorXd& q, BeamLinearisation* lin) const;
  /// The free motion's residual with the elastic forces from `lin` (made at q's values): the same
  /// derivative parts as residual() to round-off, without the element forces on Jets. With beta in
  /// use (its K(q) v needs K's own derivative) it is residual().
  template <typename T>
  void residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                const BeamLinearisation& lin, VectorX<T>* r) const {
    residual_and_tangents(q, v, a, p, 1.0, Eigen::Vector2d::Zero(), r, nullptr, &lin);
  }

  /// Empty when q is a state the model describes; otherwise what is wrong with it.
  std::string check_state(const Eigen::VectorXd& q) const;

  /// S = c_m M(q) + c_d (alpha M(q) + beta K(q)) + c_k (s K(q) - lambda dQ^g_tip/dq): the Newton
  /// matrix of the residual (the tip body's velocity-dependent tangents are left out).
  void iteration_matrix(const Eigen::VectorXd& q, double c_m, double c_d, double c_k, const Parameters<double>& p,
                        double load_factor, BandedMatrix* S) const {
    iteration_matrix(q, c_m, c_d, c_k, p, load_factor, nullptr, S);
  }
  /// The same, taking the element tangents from *cache when residual_with_tangents left them at q.
  void iteration_matrix(const Eigen::VectorXd& q, double c_m, double c_d, double c_k, const Parameters<double>& p,
                        double load_factor, BeamTangentCache* cache, BandedMatrix* S) const;

  /// A band matrix of the system's shape, zeroed.
  BandedMatrix make_matrix() const { return BandedMatrix(num_dofs(), kBandwidth, kBandwidth); }

  double kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  /// Elastic plus gravitational potential energy [J] (gravity relative to the straight configuration).
  double potential_energy(const Eigen::VectorXd& q, double stiffness_factor = 1.0) const;
  /// The largest |axial strain| at the axial Gauss points.
  double max_abs_axial_strain(const Eigen::VectorXd& q) const;

 private:
  // The residual; the element tangents into *tangents when not null (double only).
  template <typename T>
  void residual_and_tangents(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                             double load_factor, const Eigen::Vector2d& tip_force_n, VectorX<T>* r,
                             std::vector<Matrix8<double>>* tangents, const BeamLinearisation* lin = nullptr) const;

  CantileverSpec spec_;
  BeamElement element_;
  std::optional<TipBody> tip_;
  Vector4<double> clamp_;
  BandedMatrix mass_;
  Eigen::VectorXd gravity_;
  Eigen::VectorXd scale_;
  Eigen::VectorXd straight_;
};

}  // namespace flexid::ancf
