// The plate's equations of motion on any scalar: elastic forces and the residual.
#include "flexid/ancf/plate_model.h"
#include "scalar_instantiation.h"

namespace flexid::ancf {

template <typename T>
void PlateModel::elastic_forces(const VectorX<T>& q, VectorX<T>* Q) const {
  Q->setZero(num_dofs());
  Vector48<T> qe;
  for (int k = 0; k < num_elements(); ++k) {
    element_.elastic_forces<T>(element_coordinates(q, k), &qe, nullptr);
    for (int i = 0; i < 48; ++i)
      if (dofs_[k][i] >= 0) (*Q)[dofs_[k][i]] += qe[i];
  }
}

template <typename T>
void PlateModel::add_edge_moment(const VectorX<T>& q, double scale, VectorX<T>* r) const {
  // theta = atan2(r_1y, r_1x): d theta / d r_1 = (-r_1y, r_1x, 0) / (r_1x^2 + r_1y^2).
  for (int j = 0; j <= ny_; ++j) {
    const int o = node_dof(nx_, j) + 3;
    const T x = q[o], y = q[o + 1], rr = x * x + y * y;
    const double m = scale * edge_weights_[j];
    (*r)[o] += m * (-y / rr);
    (*r)[o + 1] += m * (x / rr);
  }
}

template <typename T>
void PlateModel::residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a, const Parameters<T>& p,
                          double load_factor, const PlateLoad& load, VectorX<T>* r) const {
  r->setZero(num_dofs());
  const bool stiffness_damping = !is_exactly_zero(p.beta_s);
  Vector48<T> qe;
  MatrixXT<T> ke;
  for (int k = 0; k < num_elements(); ++k) {
    const Vector48<T> e = element_coordinates(q, k);
    element_.elastic_forces<T>(e, &qe, stiffness_damping ? &ke : nullptr);
    const std::array<int, 48>& d = dofs_[k];
    Vector48<T> f = p.stiffness_factor * qe;
    if (stiffness_damping) {
      Vector48<T> ve;
      for (int i = 0; i < 48; ++i) ve[i] = d[i] >= 0 ? v[d[i]] : T(0.0);
      f += (p.beta_s * p.stiffness_factor) * (ke * ve);
    }
    for (int i = 0; i < 48; ++i)
      if (d[i] >= 0) (*r)[d[i]] += f[i];
  }
  add_nonelastic_residual(q, v, a, p, load_factor, load, r);
}

template <typename T>
void PlateModel::add_nonelastic_residual(const VectorX<T>& q, const VectorX<T>& v, const VectorX<T>& a,
                                         const Parameters<T>& p, double load_factor, const PlateLoad& load,
                                         VectorX<T>* r) const {
  const int n = num_dofs();
  // Plate inertia and mass-proportional damping M (a + alpha v), gravity and the load.
  const VectorX<T> w = a + p.alpha_per_s * v;
  for (int j = 0; j + 1 < static_cast<int>(mass_outer_.size()); ++j)
    for (int k = mass_outer_[j]; k < mass_outer_[j + 1]; ++k) {
      const int i = mass_inner_[k];
      const double m = mass_value_[k];
      for (int c = 0; c < 3; ++c) (*r)[3 * i + c] += m * w[3 * j + c];
    }
  for (int i = 0; i < n; ++i) (*r)[i] -= load_factor * gravity_[i];
  if (load.force.size() == n)
    for (int i = 0; i < n; ++i) (*r)[i] -= load_factor * load.force[i];
  if (load.edge_moment_nm != 0.0) add_edge_moment(q, -load_factor * load.edge_moment_nm, r);
  if (tip_) {
    const Vector9<T> y = point_coordinates(q, tip_point_), yv = point_rates(v, tip_point_), ya = point_rates(a, tip_point_);
    Vector9<T> ft = tip_->inertia_forces<T>(y, yv, ya, p.tip_mass_factor);
    if (!is_exactly_zero(p.alpha_per_s))
      ft += p.alpha_per_s * tip_->inertia_forces<T>(y, Vector9<T>::Zero(), yv, p.tip_mass_factor);
    ft -= load_factor * tip_->gravity_forces<T>(y, spec_.gravity_m_s2, p.tip_mass_factor);
    add_point_forces(tip_point_, ft, r);
  }
}

#define FLEXID_INSTANTIATE(T)                                                                                  \
  template void PlateModel::elastic_forces<T>(const VectorX<T>&, VectorX<T>*) const;                           \
  template void PlateModel::residual<T>(const VectorX<T>&, const VectorX<T>&, const VectorX<T>&,               \
                                        const Parameters<T>&, double, const PlateLoad&, VectorX<T>*) const;
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
