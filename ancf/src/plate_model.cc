#include "flexid/ancf/plate_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "flexid/ancf/errors.h"

namespace flexid::ancf {

namespace {

PlateElement make_element(const PlateSpec& s) {
  s.validate();
  return PlateElement(s.length_m / s.elements_x, s.width_m / s.elements_y, s.thickness_m, s.density_kg_m3, s.material,
                      s.integration);
}

// (t, n, w) tip-frame coordinates to the body coordinates (t, w, n) of PlateTipBody.
Eigen::Vector3d twn(const Eigen::Vector3d& tnw) { return Eigen::Vector3d(tnw[0], tnw[2], tnw[1]); }
Eigen::Matrix3d twn(const Eigen::Matrix3d& J) {
  Eigen::Matrix3d P;
  P << 1, 0, 0, 0, 0, 1, 0, 1, 0;
  return P * J * P.transpose();
}
}  // namespace

PlateModel::PlateModel(const PlateSpec& spec)
    : spec_(spec), nx_(spec.elements_x), ny_(spec.elements_y), element_(make_element(spec)) {
  const int n = num_dofs();
  const double a = element_.length(), b = element_.width(), W = spec_.width_m;
  // Nodal coordinates of the flat plate at node (i, j).
  auto flat_node = [&](int i, int j) {
    Eigen::Matrix<double, 12, 1> c;
    c << i * a, 0.0, j * b - 0.5 * W, 1, 0, 0, 0, 0, 1, 0, 0, 0;
    return c;
  };
  flat_.resize(n);
  scale_.resize(n);
  for (int i = 1; i <= nx_; ++i)
    for (int j = 0; j <= ny_; ++j) {
      const int o = node_dof(i, j);
      flat_.segment<12>(o) = flat_node(i, j);
      scale_.segment<12>(o).head<6>().setConstant(1.0);
      scale_.segment<12>(o).head<3>().setConstant(spec_.length_m);
      scale_.segment<12>(o).segment<3>(6).setConstant(1.0);
      scale_.segment<12>(o).tail<3>().setConstant(1.0 / spec_.length_m);
    }
  // Elements k = ei * ny + ej; local node ln = il + 2 jl at mesh node (ei + il, ej + jl).
  dofs_.resize(num_elements());
  clamp_.resize(num_elements());
  for (int ei = 0; ei < nx_; ++ei)
    for (int ej = 0; ej < ny_; ++ej) {
      const int k = ei * ny_ + ej;
      for (int ln = 0; ln < 4; ++ln) {
        const int i = ei + (ln & 1), j = ej + (ln >> 1);
        const Eigen::Matrix<double, 12, 1> c = flat_node(i, j);
        for (int t = 0; t < 12; ++t) {
          dofs_[k][12 * ln + t] = i == 0 ? -1 : node_dof(i, j) + t;
          clamp_[k][12 * ln + t] = i == 0 ? c[t] : 0.0;
        }
      }
    }
  // The sparsity pattern: every pair of coordinates of an element; slots into its value array.
  std::vector<Eigen::Triplet<double>> trip;
  for (int k = 0; k < num_elements(); ++k)
    for (int i : dofs_[k])
      for (int j : dofs_[k])
        if (i >= 0 && j >= 0) trip.emplace_back(i, j, 0.0);
  pattern_.resize(n, n);
  pattern_.setFromTriplets(trip.begin(), trip.end());
  pattern_.makeCompressed();
  slots_.assign(num_elements(), std::vector<int>(48 * 48, -1));
  for (int k = 0; k < num_elements(); ++k)
    for (int jl = 0; jl < 48; ++jl) {
      const int j = dofs_[k][jl];
      if (j < 0) continue;
      const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[j];
      const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[j + 1];
      for (int il = 0; il < 48; ++il) {
        const int i = dofs_[k][il];
        if (i < 0) continue;
        const int* pos = std::lower_bound(begin, end, i);
        slots_[k][48 * jl + il] = static_cast<int>(pos - pattern_.innerIndexPtr());
      }
    }
  // Each node's 12 coordinates are consecutive in the element and in a column of the pattern: one
  // run of 12 values per (column, node), or -1 (clamped, or not consecutive: entry by entry).
  runs_.assign(num_elements(), std::array<int, 4 * 48>{});
  for (int k = 0; k < num_elements(); ++k)
    for (int jl = 0; jl < 48; ++jl)
      for (int nl = 0; nl < 4; ++nl) {
        const int* slot = &slots_[k][48 * jl + 12 * nl];
        bool run = slot[0] >= 0;
        for (int t = 1; t < 12 && run; ++t) run = slot[t] == slot[0] + t;
        runs_[k][4 * jl + nl] = run ? slot[0] : -1;
      }
  // Constant mass matrix and gravity forces.
  mass_ = make_matrix();
  gravity_.setZero(n);
  const Eigen::Matrix<double, 48, 48>& me = element_.mass_matrix();
  const Vector48<double> ge = element_.gravity_forces(spec_.gravity_m_s2);
  for (int k = 0; k < num_elements(); ++k) {
    add_element_matrix(k, me, 1.0, &mass_);
    for (int i = 0; i < 48; ++i)
      if (dofs_[k][i] >= 0) gravity_[dofs_[k][i]] += ge[i];
  }
  // The scalar part of M: the entries (3 i, 3 j) of the first component.
  mass_outer_.assign(1, 0);
  for (int j = 0; j < n; j += 3) {
    for (Matrix::InnerIterator it(mass_, j); it; ++it)
      if (it.row() % 3 == 0 && it.value() != 0.0) {
        mass_inner_.push_back(static_cast<int>(it.row()) / 3);
        mass_value_.push_back(it.value());
      }
    mass_outer_.push_back(static_cast<int>(mass_inner_.size()));
  }
  // Free-edge points, the tip body, the edge moment's shares (the integrals of the value shape
  // functions along the edge, normalised to 1).
  marker_ = free_edge_point(spec_.marker_attachment_m);
  marker_xi_ = twn(spec_.marker_offset_m);
  tip_point_ = free_edge_point(spec_.tip_body ? spec_.tip_body->attachment_m : 0.0);
  if (spec_.tip_body)
    tip_.emplace(spec_.tip_body->mass_kg, twn(spec_.tip_body->com_offset_m), twn(spec_.tip_body->inertia_kg_m2));
  edge_weights_.assign(ny_ + 1, 0.0);
  for (int j = 0; j < ny_; ++j) {
    edge_weights_[j] += 0.5 / ny_;
    edge_weights_[j + 1] += 0.5 / ny_;
  }
}

SimulationSettings PlateModel::default_simulation() {
  SimulationSettings s;
  s.integrator.refactor_every_step = true;
  s.integrator.tangent_reuse_steps = 20;
  s.statics.tolerance = 1e-8;
  return s;
}

Eigen::MatrixXd PlateModel::tip_force_directions() const {
  Eigen::MatrixXd G(num_dofs(), 3);
  for (int c = 0; c < 3; ++c) G.col(c) = point_force(spec_.tip_attachment_m(), Eigen::Vector3d::Unit(c));
  return G;
}

namespace {
// The tip frame (t, n, w) at a point with coordinates y = (r, r_1, r_2), at world position origin.
Frame frame_at(const Vector9<double>& y, const Eigen::Vector3d& origin) {
  const Eigen::Vector3d r1 = y.segment<3>(3), r2 = y.segment<3>(6);
  Frame f;
  f.origin_m = origin;
  f.t = r1.normalized();
  f.n = r2.cross(r1).normalized();
  f.w = f.t.cross(f.n);
  return f;
}
}  // namespace

Frame PlateModel::tip_frame(const Eigen::VectorXd& q) const {
  const PlateEdgePoint p = free_edge_point(spec_.tip_attachment_m());
  const Vector9<double> y = point_coordinates(q, p);
  return frame_at(y, y.head<3>());
}

Frame PlateModel::marker_frame(const Eigen::VectorXd& q) const {
  return frame_at(point_coordinates(q, marker_), marker_position<double>(q));
}

std::vector<Eigen::Vector3d> PlateModel::surface_points(const Eigen::VectorXd& q, int per_element) const {
  const int nu = nx_ * per_element + 1, nv = ny_ * per_element + 1;
  std::vector<Eigen::Vector3d> pts(static_cast<size_t>(nu) * nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int ei = std::min(i / per_element, nx_ - 1), ej = std::min(j / per_element, ny_ - 1);
      const double xi = static_cast<double>(i - ei * per_element) / per_element;
      const double eta = static_cast<double>(j - ej * per_element) / per_element;
      pts[static_cast<size_t>(i) * nv + j] = element_.position<double>(element_coordinates(q, ei * ny_ + ej), xi, eta);
    }
  return pts;
}

Parameters<double> PlateModel::nominal_parameters() const {
  Parameters<double> p;
  p.alpha_per_s = spec_.damping.alpha_per_s;
  p.beta_s = spec_.damping.beta_s;
  return p;
}

PlateEdgePoint PlateModel::free_edge_point(double across_m) const {
  const double b = element_.width();
  const double p2 = std::clamp(across_m + 0.5 * spec_.width_m, 0.0, spec_.width_m);
  const int ej = std::min(static_cast<int>(std::floor(p2 / b)), ny_ - 1);
  PlateEdgePoint p;
  p.element = (nx_ - 1) * ny_ + ej;
  p.s = element_.shape(1.0, p2 / b - ej).topRows<3>();
  return p;
}

Eigen::VectorXd PlateModel::point_force(double across_m, const Eigen::Vector3d& F) const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(num_dofs());
  Vector9<double> f = Vector9<double>::Zero();
  f.head<3>() = F;
  add_point_forces(free_edge_point(across_m), f, &r);
  return r;
}

Eigen::VectorXd PlateModel::edge_force(const Eigen::Vector3d& F) const {
  // A uniform line force F / width on the edge: int s_k dp2 per element, (b/2, b^2/12, b/2, -b^2/12).
  Eigen::VectorXd r = Eigen::VectorXd::Zero(num_dofs());
  const double b = element_.width(), f = 1.0 / spec_.width_m;
  for (int j = 0; j < ny_; ++j) {
    const int o0 = node_dof(nx_, j), o1 = node_dof(nx_, j + 1);
    r.segment<3>(o0) += f * (b / 2) * F;
    r.segment<3>(o0 + 6) += f * (b * b / 12) * F;
    r.segment<3>(o1) += f * (b / 2) * F;
    r.segment<3>(o1 + 6) -= f * (b * b / 12) * F;
  }
  return r;
}

PlateModel::Matrix PlateModel::make_matrix() const {
  // Built from the pattern's arrays (not copied: Eigen 3.4's SparseMatrix copy reads a flag of the
  // source that UBSan reports as an uninitialised bool).
  Matrix m(pattern_.rows(), pattern_.cols());
  const Eigen::Index nnz = pattern_.nonZeros();
  m.resizeNonZeros(nnz);
  std::copy(pattern_.outerIndexPtr(), pattern_.outerIndexPtr() + pattern_.outerSize() + 1, m.outerIndexPtr());
  std::copy(pattern_.innerIndexPtr(), pattern_.innerIndexPtr() + nnz, m.innerIndexPtr());
  std::fill(m.valuePtr(), m.valuePtr() + nnz, 0.0);
  return m;
}

template <typename ElementMatrix>
void PlateModel::add_element_matrix(int k, const ElementMatrix& ke, double c, Matrix* S) const {
  double* val = S->valuePtr();
  const std::vector<int>& slot = slots_[k];
  const std::array<int, 4 * 48>& run = runs_[k];
  for (int jl = 0; jl < 48; ++jl)
    for (int nl = 0; nl < 4; ++nl) {
      const int s0 = run[4 * jl + nl];
      if (s0 >= 0) {
        Eigen::Map<Eigen::Matrix<double, 12, 1>>(val + s0) += c * ke.col(jl).template segment<12>(12 * nl);
        continue;
      }
      for (int il = 12 * nl; il < 12 * nl + 12; ++il) {
        const int s = slot[48 * jl + il];
        if (s >= 0) val[s] += c * ke(il, jl);
      }
    }
}

void PlateModel::iteration_matrix(const Eigen::VectorXd& q, double c_m, double c_d, double c_k,
                                  const Parameters<double>& p, double load_factor, PlateTangentCache* cache,
                                  Matrix* S) const {
  const double cmass = c_m + c_d * p.alpha_per_s;
  const double cstiff = c_k * p.stiffness_factor + c_d * p.beta_s * p.stiffness_factor;
  const int nnz = static_cast<int>(pattern_.nonZeros());
  double* val = S->valuePtr();
  const double* mval = mass_.valuePtr();
  for (int i = 0; i < nnz; ++i) val[i] = cmass * mval[i];
  const bool fused = cache && cache->membrane_valid && cache->membrane_q.size() == q.size() && cache->membrane_q == q;
  if (cache) cache->membrane_valid = false;
  if (cstiff != 0.0 && fused) {
    // The residual's pass left the tangents at this q.
    for (int k = 0; k < num_elements(); ++k) add_element_matrix(k, cache->membrane[k] + cache->bending[k], cstiff, S);
    cache->age = cache->bending_fresh ? 1 : cache->age + 1;
  } else if (cstiff != 0.0) {
    PlateElement::Matrix48 ke;
    const bool reuse = cache && cache->bending_reusable(num_elements());
    if (cache && !reuse) cache->bending.resize(num_elements());
    for (int k = 0; k < num_elements(); ++k) {
      const Vector48<double> e = element_coordinates(q, k);
      if (reuse) {
        element_.split_forces(e, nullptr, &ke, nullptr);
        ke += cache->bending[k];
      } else if (cache) {
        element_.split_forces(e, nullptr, &ke, &cache->bending[k]);
        ke += cache->bending[k];
      } else {
        element_.split_forces(e, nullptr, &ke, &ke);
      }
      add_element_matrix(k, ke, cstiff, S);
    }
    if (cache) cache->age = reuse ? cache->age + 1 : 1;
  }
  if (tip_) {
    const Vector9<double> y = point_coordinates(q, tip_point_);
    const Eigen::Matrix<double, 9, 9> st =
        cmass * tip_->mass_matrix(y, p.tip_mass_factor) -
        (c_k * load_factor) * tip_->gravity_stiffness(spec_.gravity_m_s2, p.tip_mass_factor);
    // Pull back through y = W e: W^T st W on the tip's element.
    Eigen::Matrix<double, 9, 48> Wm = Eigen::Matrix<double, 9, 48>::Zero();
    for (int m = 0; m < 16; ++m)
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) Wm(3 * k + c, 3 * m + c) = tip_point_.s(k, m);
    const Eigen::Matrix<double, 48, 48> ke = Wm.transpose() * st * Wm;
    add_element_matrix(tip_point_.element, ke, 1.0, S);
  }
}

void PlateModel::residual_with_tangents(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                                        const Parameters<double>& p, PlateTangentCache* cache, Eigen::VectorXd* r) const {
  const int ne = num_elements();
  r->setZero(num_dofs());
  const bool bending_fresh = !cache->bending_reusable(ne);
  cache->membrane.resize(ne);
  if (bending_fresh) cache->bending.resize(ne);
  const bool stiffness_damping = p.beta_s != 0.0;
  Vector48<double> qe, ve;
  PlateElement::Matrix48 kb;
  for (int k = 0; k < ne; ++k) {
    const Vector48<double> e = element_coordinates(q, k);
    element_.split_forces(e, &qe, &cache->membrane[k], bending_fresh ? &cache->bending[k] : nullptr);
    const std::array<int, 48>& d = dofs_[k];
    Vector48<double> f = p.stiffness_factor * qe;
    if (stiffness_damping) {
      // beta s K(q) v needs the exact tangent: the bending part at q too.
      if (!bending_fresh) element_.split_forces(e, nullptr, nullptr, &kb);
      for (int i = 0; i < 48; ++i) ve[i] = d[i] >= 0 ? v[d[i]] : 0.0;
      f += (p.beta_s * p.stiffness_factor) * ((cache->membrane[k] + (bending_fresh ? cache->bending[k] : kb)) * ve);
    }
    for (int i = 0; i < 48; ++i)
      if (d[i] >= 0) (*r)[d[i]] += f[i];
  }
  add_nonelastic_residual(q, v, a, p, 1.0, no_load_, r);
  cache->membrane_q = q;
  cache->membrane_valid = true;
  cache->bending_fresh = bending_fresh;
}

void PlateModel::add_load_stiffness(const Eigen::VectorXd& q, const PlateLoad& load, double c, Matrix* S) const {
  if (load.edge_moment_nm == 0.0) return;
  // -d/dr_1 of M_j (-y, x) / (x^2 + y^2): the Hessian of M_j theta, negated.
  for (int j = 0; j <= ny_; ++j) {
    const int o = node_dof(nx_, j) + 3;
    const double x = q[o], y = q[o + 1], rr = x * x + y * y, m = load.edge_moment_nm * edge_weights_[j];
    const double hxx = 2 * x * y / (rr * rr), hxy = (y * y - x * x) / (rr * rr);
    S->coeffRef(o, o) -= c * m * hxx;
    S->coeffRef(o, o + 1) -= c * m * hxy;
    S->coeffRef(o + 1, o) -= c * m * hxy;
    S->coeffRef(o + 1, o + 1) += c * m * hxx;
  }
}

double PlateModel::max_abs_membrane_strain(const Eigen::VectorXd& q) const {
  // At the sample points of the assumed strains (between them the bicubic interpolation of a
  // strongly bent coarse element has spurious strains that the energy does not see).
  double m = 0.0;
  for (int k = 0; k < num_elements(); ++k)
    m = std::max(m, element_.max_abs_membrane_sample(element_coordinates(q, k)));
  return m;
}

std::string PlateModel::check_state(const Eigen::VectorXd& q) const {
  if (!q.allFinite()) return "coordinates are not finite";
  const double eps = max_abs_membrane_strain(q);
  if (!(eps <= kMaxMembraneStrain)) {
    std::ostringstream s;
    s << "membrane strain " << eps << " exceeds " << kMaxMembraneStrain << " (the integration diverged)";
    return s.str();
  }
  return {};
}

double PlateModel::kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  double e = 0.5 * v.dot(mass_ * v);
  if (tip_) e += tip_->kinetic_energy(point_coordinates(q, tip_point_), point_rates(v, tip_point_));
  return e;
}

double PlateModel::potential_energy(const Eigen::VectorXd& q, double stiffness_factor) const {
  double u = 0.0;
  for (int k = 0; k < num_elements(); ++k) u += element_.strain_energy(element_coordinates(q, k));
  u *= stiffness_factor;
  u -= gravity_.dot(q - flat_);
  if (tip_) {
    const Eigen::VectorXd f = flat_;
    u += tip_->potential_energy(point_coordinates(q, tip_point_), spec_.gravity_m_s2) -
         tip_->potential_energy(point_coordinates(f, tip_point_), spec_.gravity_m_s2);
  }
  return u;
}

}  // namespace flexid::ancf
