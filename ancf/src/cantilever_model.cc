#include "flexid/ancf/cantilever_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "flexid/ancf/scalar_types.h"
#include "scalar_instantiation.h"

namespace flexid::ancf {

namespace {
BeamElement make_element(const CantileverSpec& s) {
  s.validate();
  const double A = s.section.area_m2(), I = s.section.second_moment_m4();
  return BeamElement(s.length_m / s.elements, s.youngs_modulus_pa * A, s.youngs_modulus_pa * I, s.density_kg_m3 * A,
                     s.integration);
}
}  // namespace

CantileverModel::CantileverModel(const CantileverSpec& spec) : spec_(spec), element_(make_element(spec)) {
  if (spec_.tip_body)
    tip_.emplace(spec_.tip_body->mass_kg, spec_.tip_body->com_offset_m, spec_.tip_body->inertia_kg_m2);
  const int n = num_dofs();
  const Eigen::Vector2d dir(std::cos(spec_.clamp_angle_rad), std::sin(spec_.clamp_angle_rad));
  clamp_ << 0.0, 0.0, dir[0], dir[1];

  mass_ = make_matrix();
  gravity_.setZero(n);
  const Matrix8<double>& me = element_.mass_matrix();
  const Vector8<double> ge = element_.gravity_forces(spec_.gravity_m_s2);
  for (int k = 0; k < spec_.elements; ++k) {
    const int first = k == 0 ? 4 : 0, offset = 4 * (k - 1);
    for (int i = first; i < 8; ++i) {
      gravity_[offset + i] += ge[i];
      for (int j = first; j < 8; ++j) mass_(offset + i, offset + j) += me(i, j);
    }
  }

  scale_.resize(n);
  straight_.resize(n);
  const double le = element_.length();
  for (int node = 1; node <= spec_.elements; ++node) {
    const int o = 4 * (node - 1);
    scale_.segment<4>(o) << spec_.length_m, spec_.length_m, 1.0, 1.0;
    straight_.segment<2>(o) = node * le * dir;
    straight_.segment<2>(o + 2) = dir;
  }
}

Parameters<double> CantileverModel::nominal_parameters() const {
  Parameters<double> p;
  p.alpha_per_s = spec_.damping.alpha_per_s;
  p.beta_s = spec_.damping.beta_s;
  return p;
}

Eigen::MatrixXd CantileverModel::tip_force_directions() const {
  const int n = num_dofs();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, 2);
  G(n - 4, 0) = 1.0;
  G(n - 3, 1) = 1.0;
  return G;
}

Frame CantileverModel::tip_frame(const Eigen::VectorXd& q) const {
  const Eigen::Vector4d e = q.tail<4>();
  const Eigen::Vector2d t = e.tail<2>().normalized();
  Frame f;
  f.origin_m << e[0], e[1], 0.0;
  f.t << t.x(), t.y(), 0.0;
  f.n << -t.y(), t.x(), 0.0;
  f.w = Eigen::Vector3d::UnitZ();
  return f;
}

Frame CantileverModel::marker_frame(const Eigen::VectorXd& q) const {
  Frame f = tip_frame(q);
  const Eigen::Vector2d m = marker_position<double>(q);
  f.origin_m << m.x(), m.y(), 0.0;
  return f;
}

std::vector<Eigen::Vector2d> CantileverModel::centreline(const Eigen::VectorXd& q, int per_element) const {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(static_cast<size_t>(spec_.elements * per_element + 1));
  for (int k = 0; k < spec_.elements; ++k) {
    const Vector8<double> e = element_coordinates(q, k);
    for (int i = (k == 0 ? 0 : 1); i <= per_element; ++i)
      pts.push_back(element_.position(e, static_cast<double>(i) / per_element));
  }
  return pts;
}

BandedMatrix CantileverModel::mass_matrix(const Eigen::VectorXd& q, double tip_mass_factor) const {
  BandedMatrix M = mass_;
  if (tip_) {
    const Eigen::Matrix4d mt = tip_->mass_matrix(q.tail<4>(), tip_mass_factor);
    const int o = num_dofs() - 4;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) M(o + i, o + j) += mt(i, j);
  }
  return M;
}

namespace {
// Q + K (e - e*) in T: the value parts as given, the derivative parts K times e's.
template <typename T>
void linearised_forces(const Vector8<double>& Q, const Matrix8<double>& K, const Vector8<double>& e_star,
                       const Vector8<T>& e, Vector8<T>* out) {
  if constexpr (kIsPlainScalar<T>) {
    *out = Q + K * (e - e_star);
  } else {
    constexpr int np = 1 + derivative_count<T>();
    Eigen::Matrix<double, 8, np> parts;
    for (int i = 0; i < 8; ++i) {
      parts(i, 0) = e[i].a - e_star[i];
      parts.template block<1, np - 1>(i, 1) = e[i].v.transpose();
    }
    const Eigen::Matrix<double, 8, np> kp = K * parts;
    for (int i = 0; i < 8; ++i) {
      (*out)[i].a = Q[i] + kp(i, 0);
      (*out)[i].v = kp.template block<1, np - 1>(i, 1).transpose();
    }
  }
}
}  // namespace

void CantileverModel::iteration_matrix(const Eigen::VectorXd& q, double c_m, double c_d, double c_k,
                                       const Parameters<double>& p, double load_factor, BeamTangentCache* cache,
                                       BandedMatrix* S) const {
  S->assign_scaled(mass_, c_m + c_d * p.alpha_per_s);
  const double ck = c_k * p.stiffness_factor + c_d * p.beta_s * p.stiffness_factor;
  const bool cached = cache && cache->valid && cache->q.size() == q.size() && cache->q == q;
  if (cache) cache->valid = false;
  if (ck != 0.0) {
    Vector8<double> qe;
    Matrix8<double> ke;
    for (int k = 0; k < spec_.elements; ++k) {
      if (!cached) element_.elastic_forces(element_coordinates<double>(q, k), &qe, &ke);
      const Matrix8<double>& kk = cached ? cache->stiffness[static_cast<size_t>(k)] : ke;
      const int first = k == 0 ? 4 : 0;  // the clamp's rows are not unknowns
      const int offset = 4 * (k - 1);
      for (int j = first; j < 8; ++j)
        for (int i = first; i < 8; ++i) (*S)(offset + i, offset + j) += ck * kk(i, j);
    }
  }
  if (tip_) {
    const Vector4<double> qt = q.tail<4>();
    const Eigen::Matrix4d mt = tip_->mass_matrix(qt, p.tip_mass_factor);
    const Eigen::Matrix4d kg = tip_->gravity_stiffness(qt, spec_.gravity_m_s2, p.tip_mass_factor);
    const Eigen::Matrix4d st = (c_m + c_d * p.alpha_per_s) * mt - (c_k * load_factor) * kg;
    const int o = num_dofs() - 4;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) (*S)(o + i, o + j) += st(i, j);
  }
}

double CantileverModel::kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  Eigen::VectorXd Mv;
  mass_.multiply(v, Mv);
  double e = 0.5 * v.dot(Mv);
  if (tip_) e += tip_->kinetic_energy(q.tail<4>(), v.tail<4>());
  return e;
}

double CantileverModel::potential_energy(const Eigen::VectorXd& q, double stiffness_factor) const {
  double u = 0.0;
  for (int k = 0; k < spec_.elements; ++k) u += element_.strain_energy(element_coordinates(q, k));
  u *= stiffness_factor;
  u -= gravity_.dot(q - straight_);
  if (tip_) {
    const Vector4<double> qt = q.tail<4>(), q0 = straight_.tail<4>();
    u += tip_->potential_energy(qt, spec_.gravity_m_s2) - tip_->potential_energy(q0, spec_.gravity_m_s2);
  }
  return u;
}

double CantileverModel::max_abs_axial_strain(const Eigen::VectorXd& q) const {
  const GaussRule rule = GaussRule::points(spec_.integration.axial_points);
  double m = 0.0;
  for (int k = 0; k < spec_.elements; ++k) {
    const Vector8<double> e = element_coordinates(q, k);
    for (int g = 0; g < rule.n; ++g) m = std::max(m, std::abs(element_.axial_strain(e, rule.xi[g])));
  }
  return m;
}

std::string CantileverModel::check_state(const Eigen::VectorXd& q) const {
  if (!q.allFinite()) return "coordinates are not finite";
  const double eps = max_abs_axial_strain(q);
  if (eps > kMaxAxialStrain) {
    std::ostringstream s;
    s << "axial strain " << eps << " exceeds " << kMaxAxialStrain << " (the integration diverged)";
    return s.str();
  }
  return {};
}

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
  residual_and_tangents(q, v, a, p, load_factor, tip_force_n, r, nullptr);
}

void CantileverModel::residual_with_tangents(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                             const Eigen::VectorXd& a, const Parameters<double>& p,
                                             BeamTangentCache* cache, Eigen::VectorXd* r) const {
  cache->stiffness.resize(static_cast<size_t>(spec_.elements));
  residual_and_tangents(q, v, a, p, 1.0, Eigen::Vector2d::Zero(), r, &cache->stiffness);
  cache->q = q;
  cache->valid = true;
}

void CantileverModel::linearise(const Eigen::VectorXd& q, BeamLinearisation* lin) const {
  const size_t ne = static_cast<size_t>(spec_.elements);
  lin->coordinates.resize(ne);
  lin->forces.resize(ne);
  lin->tangents.stiffness.resize(ne);
  for (size_t k = 0; k < ne; ++k) {
    lin->coordinates[k] = element_coordinates(q, static_cast<int>(k));
    element_.elastic_forces(lin->coordinates[k], &lin->forces[k], &lin->tangents.stiffness[k]);
  }
  lin->tangents.q = q;
  lin->tangents.valid = true;
}

template <typename T>
void CantileverModel::residual_and_tangents(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a,
                                            const Parameters<T>& p, double load_factor,
                                            const Eigen::Vector2d& tip_force_n, VectorX<T>* r,
                                            std::vector<Matrix8<double>>* tangents,
                                            const BeamLinearisation* lin) const {
  const int n = num_dofs();
  r->setZero(n);
  // Elastic forces and, when beta is in use, the stiffness-proportional damping beta K(q) v.
  const bool stiffness_damping = !is_exactly_zero(p.beta_s);
  if (stiffness_damping) lin = nullptr;
  Vector8<T> qe;
  Matrix8<T> ke;
  for (int k = 0; k < spec_.elements; ++k) {
    const Vector8<T> e = element_coordinates(q, k);
    if (lin) {
      const size_t ks = static_cast<size_t>(k);
      linearised_forces(lin->forces[ks], lin->tangents.stiffness[ks], lin->coordinates[ks], e, &qe);
    } else {
      element_.elastic_forces(e, &qe, stiffness_damping || tangents ? &ke : nullptr);
    }
    if constexpr (kIsPlainScalar<T>) {
      if (tangents) (*tangents)[static_cast<size_t>(k)] = ke;
    }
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

#define FLEXID_INSTANTIATE(T)                                                                             \
  template void CantileverModel::elastic_forces<T>(const VectorX<T>&, VectorX<T>*, BandedMatrix*) const;   \
  template void CantileverModel::residual<T>(const VectorX<T>&, const VectorX<T>&, const VectorX<T>&,      \
                                             const Parameters<T>&, double, const Eigen::Vector2d&, VectorX<T>*) const; \
  template void CantileverModel::residual_and_tangents<T>(const VectorX<T>&, const VectorX<T>&, const VectorX<T>&, \
                                                          const Parameters<T>&, double, const Eigen::Vector2d&, VectorX<T>*, \
                                                          std::vector<Matrix8<double>>*, const BeamLinearisation*) const;
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
