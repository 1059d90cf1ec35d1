// The constant model of a cantilever plate (mesh, clamp, element, tip body, mass matrix, gravity) and
// the stages of its equations of motion, in the form GeneralizedAlpha and solve_static expect.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flexid/ancf/frame.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/plate.h"
#include "flexid/ancf/plate_element.h"
#include "flexid/ancf/plate_solver.h"
#include "flexid/ancf/plate_tip_body.h"
#include "flexid/ancf/scalar.h"
#include "flexid/ancf/simulation_settings.h"

namespace flexid::ancf {

/// A constant load for statics: generalized forces (size num_dofs(), or empty for none) and a moment
/// about world z on the free edge [N m], shared by its nodes like a uniform line moment. The moment is
/// conservative (work M theta, theta the angle of dr/dp1 in the x-y plane), so it bends the plate
/// into the x-y plane and a strip rolls into a circle.
struct PlateLoad {
  Eigen::VectorXd force;
  double edge_moment_nm = 0.0;
};

/// Element bending tangents kept from an earlier configuration (PlateElement::split_forces): the
/// integrator's cache for PlateModel::iteration_matrix.
struct PlateTangentCache {
  std::vector<PlateElement::Matrix48> bending;
  int age = -1;     ///< iteration matrices formed from them since they were computed; -1: none
  int max_age = 0;  ///< form at most this many from them (0: the bending parts are always fresh)
  void invalidate() { age = -1; }
  bool bending_reusable(int elements) const {
    return age >= 0 && age < max_age && static_cast<int>(bending.size()) == elements;
  }

  // Left by PlateModel::residual_with_tangents for the iteration matrix at the same q: the
  // membrane tangents (and the bending ones, when they were due) from the residual's own pass.
  std::vector<PlateElement::Matrix48> membrane;
  Eigen::VectorXd membrane_q;
  bool membrane_valid = false, bending_fresh = false;
};

/// A point of the free edge: its element and the shape-function rows giving y = (r, r_1, r_2) there.
struct PlateEdgePoint {
  int element = 0;
  Eigen::Matrix<double, 3, 16> s;  ///< rows S, S_1, S_2 at the point
};

/// Generalized coordinates: the free nodes (i, j), i = 1..nx along the length, j = 0..ny across,
/// numbered (i - 1)(ny + 1) + j, each (r, r_1, r_2, r_12) in R^12: q has 12 nx (ny + 1) entries.
/// Equations of motion (the paper's eq. 10 with the tip body and Rayleigh damping):
///   M a + Q_tip,in(q, v, a) + alpha (M v + M_tip v) + beta s K(q) v + s Q^e(q)
///     = lambda (Q^g + Q^g_tip(q) + F + Q_moment(q))
/// with s = Parameters::stiffness_factor, lambda a load factor (1 in dynamics), F and the moment from a
/// PlateLoad.
/// A model of the structure concept (structure.h): kDim 3, the marker moves in x, y and z.
class PlateModel {
 public:
  static constexpr int kDim = 3;
  static constexpr const char* kName = "plate";
  using Spec = PlateSpec;
  using Matrix = Eigen::SparseMatrix<double>;
  using Solver = PlateSolver;
  using Load = PlateLoad;
  using TangentCache = PlateTangentCache;
  /// A state is rejected when a membrane strain exceeds this (a steel plate would have yielded long
  /// before, so the integration diverged).
  static constexpr double kMaxMembraneStrain = 0.05;

  explicit PlateModel(const PlateSpec& spec);

  const PlateSpec& spec() const { return spec_; }
  const PlateElement& element() const { return element_; }
  int num_elements() const { return nx_ * ny_; }
  int num_dofs() const { return 12 * nx_ * (ny_ + 1); }
  const std::optional<PlateTipBody>& tip_body() const { return tip_; }
  Parameters<double> nominal_parameters() const;

  /// A thin plate's solver settings. Its membrane stiffness turns with it: the iteration matrix is
  /// refactorised every step. Its bending tangent turns slowly (stiffness ~ h^3 against the
  /// membrane's ~ h): the elements' bending tangents are reused for 20 iteration matrices (the paper's
  /// plate still takes 2.0 Newton iterations per step). Statics stop at 1e-8 of the unit-aware norm
  /// (4 nm on a 0.4 m plate): the round-off of the membrane forces (E h 1e-16 b ~ 1e-9 N) moves the
  /// soft bending directions by ~1e-10 m, so the default 1e-11 can be out of reach.
  static SimulationSettings default_simulation();

  /// First coordinate of free node (i, j), i = 1..nx, j = 0..ny.
  int node_dof(int i, int j) const { return 12 * ((i - 1) * (ny_ + 1) + j); }
  /// The flat, unstrained configuration.
  Eigen::VectorXd reference_configuration() const { return flat_; }
  /// A force F [N] on the tip (PlateSpec::tip_attachment_m on the free edge): the load of a static solve.
  PlateLoad tip_load(const Eigen::Vector3d& force_n) const { return {point_force(spec_.tip_attachment_m(), force_n), 0.0}; }
  /// The generalized forces of a unit force on the tip along x, y and z (num_dofs x 3).
  Eigen::MatrixXd tip_force_directions() const;
  /// The tip frame (frame.h) at the tip's attachment and at the marker: t = r_1 / |r_1|,
  /// n = (r_2 x r_1) / |r_2 x r_1|, w = t x n.
  Frame tip_frame(const Eigen::VectorXd& q) const;
  Frame marker_frame(const Eigen::VectorXd& q) const;
  /// The deformed mid-surface at a grid of (nx per_element + 1) x (ny per_element + 1) points,
  /// along the length first (index i (ny per_element + 1) + j) [m].
  std::vector<Eigen::Vector3d> surface_points(const Eigen::VectorXd& q, int per_element = 4) const;
  /// Weights of the unit-aware norm: the length for positions, 1 for slopes, 1 / length for twists.
  const Eigen::VectorXd& coordinate_scale() const { return scale_; }

  /// Nodal coordinates of element k = ei * ny + ej, the clamp's fixed ones included.
  template <typename T>
  Vector48<T> element_coordinates(const VectorX<T>& q, int k) const {
    Vector48<T> e;
    const std::array<int, 48>& d = dofs_[k];
    for (int i = 0; i < 48; ++i) e[i] = d[i] >= 0 ? q[d[i]] : T(clamp_[k][i]);
    return e;
  }

  /// The point of the free edge `across_m` from its centre (world z of the flat plate).
  PlateEdgePoint free_edge_point(double across_m) const;
  /// y = (r, r_1, r_2) at an edge point, and its rate for velocities v.
  template <typename T>
  Vector9<T> point_coordinates(const VectorX<T>& q, const PlateEdgePoint& p) const {
    const Vector48<T> e = element_coordinates(q, p.element);
    Vector9<T> y = Vector9<T>::Zero();
    for (int m = 0; m < 16; ++m)
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) y[3 * k + c] += p.s(k, m) * e[3 * m + c];
    return y;
  }
  template <typename T>
  Vector9<T> point_rates(const VectorX<T>& v, const PlateEdgePoint& p) const {
    Vector9<T> y = Vector9<T>::Zero();
    const std::array<int, 48>& d = dofs_[p.element];
    for (int m = 0; m < 16; ++m)
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c)
          if (d[3 * m + c] >= 0) y[3 * k + c] += p.s(k, m) * v[d[3 * m + c]];
    return y;
  }
  /// Adds the generalized forces of f (forces on y = (r, r_1, r_2) at the point) into *r.
  template <typename T>
  void add_point_forces(const PlateEdgePoint& p, const Vector9<T>& f, VectorX<T>* r) const {
    const std::array<int, 48>& d = dofs_[p.element];
    for (int m = 0; m < 16; ++m)
      for (int c = 0; c < 3; ++c) {
        if (d[3 * m + c] < 0) continue;
        T acc(0.0);
        for (int k = 0; k < 3; ++k) acc += p.s(k, m) * f[3 * k + c];
        (*r)[d[3 * m + c]] += acc;
      }
  }
  const PlateEdgePoint& marker_point() const { return marker_; }
  const PlateEdgePoint& tip_point() const { return tip_point_; }

  /// The marker (spec.marker_offset_m in the tip frame at spec.marker_attachment_m) [m], [m/s].
  template <typename T>
  Vec3<T> marker_position(const VectorX<T>& q) const {
    return PlateTipBody::point<T>(point_coordinates(q, marker_), marker_xi_);
  }
  template <typename T>
  Vec3<T> marker_velocity(const VectorX<T>& q, const VectorX<T>& v) const {
    return PlateTipBody::point_velocity<T>(point_coordinates(q, marker_), point_rates(v, marker_), marker_xi_);
  }

  /// Generalized forces of a force F [N] on the edge point `across_m` from the free edge's centre.
  Eigen::VectorXd point_force(double across_m, const Eigen::Vector3d& F) const;
  /// Generalized forces of a total force F [N] spread uniformly along the free edge.
  Eigen::VectorXd edge_force(const Eigen::Vector3d& F) const;

  /// The plate's constant mass matrix (without the tip body) and gravity forces.
  const Matrix& plate_mass_matrix() const { return mass_; }
  const Eigen::VectorXd& plate_gravity_forces() const { return gravity_; }

  /// Q^e(q) for the model's material.
  template <typename T>
  void elastic_forces(const VectorX<T>& q, VectorX<T>* Q) const;

  template <typename T>
  void residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                double load_factor, const PlateLoad& load, VectorX<T>* r) const;
  /// The residual of the free motion (load factor 1, no load).
  template <typename T>
  void residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                VectorX<T>* r) const {
    residual(q, v, a, p, 1.0, no_load_, r);
  }

  /// residual<double>, and in the same pass over the elements their membrane tangents at q (and the
  /// bending ones when the cache's are not reusable) into *cache, for the iteration matrix that
  /// Newton forms next at this q (which then skips the elements' second pass).
  void residual_with_tangents(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                              const Parameters<double>& p, PlateTangentCache* cache, Eigen::VectorXd* r) const;

  /// S = c_m (M + M_tip) + c_d (alpha (M + M_tip) + beta s K) + c_k (s K - lambda dQ^g_tip/dq):
  /// the Newton matrix of the residual (the tip body's velocity tangents are left out, and so is the
  /// edge moment's stiffness, which add_load_stiffness adds).
  void iteration_matrix(const Eigen::VectorXd& q, double c_m, double c_d, double c_k, const Parameters<double>& p,
                        double load_factor, Matrix* S) const {
    iteration_matrix(q, c_m, c_d, c_k, p, load_factor, nullptr, S);
  }
  /// The same with the elements' bending tangents taken from *cache while it is young enough
  /// (cache->age < cache->max_age), else computed and stored there: only the Newton matrix differs,
  /// by the bending stiffness's change since (small against the membrane's, which is always fresh).
  void iteration_matrix(const Eigen::VectorXd& q, double c_m, double c_d, double c_k, const Parameters<double>& p,
                        double load_factor, PlateTangentCache* cache, Matrix* S) const;
  /// S += c (-d/dq of the load's forces) for a configuration-dependent load (the edge moment).
  void add_load_stiffness(const Eigen::VectorXd& q, const PlateLoad& load, double c, Matrix* S) const;
  /// A zeroed matrix of the model's sparsity pattern.
  Matrix make_matrix() const;

  /// Empty when q is a state the model describes; otherwise what is wrong with it.
  std::string check_state(const Eigen::VectorXd& q) const;
  double max_abs_membrane_strain(const Eigen::VectorXd& q) const;

  double kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  /// Elastic plus gravitational potential energy [J], gravity relative to the flat configuration.
  double potential_energy(const Eigen::VectorXd& q, double stiffness_factor = 1.0) const;

 private:
  template <typename T>
  void add_edge_moment(const VectorX<T>& q, double scale, VectorX<T>* r) const;
  // Everything of the residual but the elastic and stiffness-damping forces.
  template <typename T>
  void add_nonelastic_residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                               double load_factor, const PlateLoad& load, VectorX<T>* r) const;
  template <typename ElementMatrix>
  void add_element_matrix(int k, const ElementMatrix& ke, double c, Matrix* S) const;

  PlateSpec spec_;
  int nx_, ny_;
  PlateElement element_;
  std::optional<PlateTipBody> tip_;
  PlateEdgePoint tip_point_, marker_;
  Eigen::Vector3d marker_xi_;
  std::vector<std::array<int, 48>> dofs_;      // global dof of each element coordinate, -1 when clamped
  std::vector<Vector48<double>> clamp_;        // the clamped values
  std::vector<std::vector<int>> slots_;        // element (i, j) -> index into the matrix values, -1 if none
  std::vector<std::array<int, 4 * 48>> runs_;  // element (column, node) -> first of 12 consecutive slots, or -1
  std::vector<double> edge_weights_;           // share of the edge moment of free-edge node j
  Matrix pattern_, mass_;
  // The mass matrix is M_scalar (x) I3 (positions and slopes interpolated alike in x, y, z): its
  // scalar part in CSC form, on coordinates d / 3, for the residual's M (a + alpha v).
  std::vector<int> mass_outer_, mass_inner_;
  std::vector<double> mass_value_;
  Eigen::VectorXd gravity_, scale_, flat_;
  PlateLoad no_load_;
};

}  // namespace flexid::ancf
