// The planar ANCF beam element's strain energy, elastic forces and tangent stiffness.
#include "flexid/ancf/beam_element.h"

#include "scalar_instantiation.h"

namespace flexid::ancf {

template <typename T>
T BeamElement::strain_energy(const Vector8<T>& e) const {
  T u(0.0);
  for (int g = 0; g < axial_.n; ++g) {
    const T eps = axial_strain(e, axial_.xi[g]);
    u += 0.5 * EA_ * l_ * axial_.weight[g] * eps * eps;
  }
  for (int g = 0; g < bending_.n; ++g) {
    const T k = curvature(e, bending_.xi[g]);
    u += 0.5 * EI_ * l_ * bending_.weight[g] * k * k;
  }
  return u;
}

template <typename T>
void BeamElement::elastic_forces(const Vector8<T>& e, Vector8<T>* forces, Matrix8<T>* stiffness) const {
  using std::sqrt;
  using M2 = Eigen::Matrix<T, 2, 2>;
  forces->setZero();
  if (stiffness) stiffness->setZero();
  // Axial part: f = EA/2 eps^2 depends on a = r' only.
  for (int g = 0; g < axial_.n; ++g) {
    const std::array<double, 4>& ds = axial_ds_[g];
    const Vector2<T> a = combine(ds, e);
    const T len = sqrt(a.squaredNorm());
    const Vector2<T> t = a / len;
    const T eps = len - T(1.0);
    const double w = axial_w_[g];
    const Vector2<T> grad = (w * eps) * t;  // df/da
    for (int k = 0; k < 4; ++k) forces->template segment<2>(2 * k) += ds[k] * grad;
    if (stiffness) {
      // d2f/da2 = EA ( t t^T + eps (I - t t^T) / |a| )
      const T c = eps / len;
      M2 haa = (w * (T(1.0) - c)) * (t * t.transpose());
      haa.diagonal().array() += w * c;
      for (int k = 0; k < 4; ++k)
        for (int m = k; m < 4; ++m) stiffness->template block<2, 2>(2 * k, 2 * m) += (ds[k] * ds[m]) * haa;
    }
  }
  // Bending part: f = EI/2 kappa^2, kappa = c / q with c = a x b, q = a . a, a = r', b = r''.
  for (int g = 0; g < bending_.n; ++g) {
    const std::array<double, 4>& ds = bending_ds_[g];
    const std::array<double, 4>& d2s = bending_d2s_[g];
    const Vector2<T> a = combine(ds, e), b = combine(d2s, e);
    const T q = a.squaredNorm();
    const T iq = T(1.0) / q;
    const T c = a[0] * b[1] - a[1] * b[0];
    const T kappa = c * iq;
    const Vector2<T> p(b[1], -b[0]);      // dc/da
    const Vector2<T> aperp(-a[1], a[0]);  // dc/db
    const Vector2<T> dk_da = (p - (2.0 * kappa) * a) * iq;
    const Vector2<T> dk_db = aperp * iq;
    const double w = bending_w_[g];
    const Vector2<T> ga = (w * kappa) * dk_da, gb = (w * kappa) * dk_db;
    for (int k = 0; k < 4; ++k) forces->template segment<2>(2 * k) += ds[k] * ga + d2s[k] * gb;
    if (stiffness) {
      const T iq2 = iq * iq;
      // Second derivatives of kappa (d2/db2 = 0):
      //   d2k/da2  = -2 (p a^T + a p^T) / q^2 - 2 c / q^2 I + 8 c a a^T / q^3
      //   d2k/dadb = -R / q - 2 a aperp^T / q^2, with dp/db = -R, R the +90 deg rotation.
      M2 kaa = (-2.0 * iq2) * (p * a.transpose() + a * p.transpose()) + (8.0 * c * iq2 * iq) * (a * a.transpose());
      kaa.diagonal().array() -= 2.0 * c * iq2;
      M2 kab = (-2.0 * iq2) * (a * aperp.transpose());
      kab(0, 1) += iq;
      kab(1, 0) -= iq;
      // d2f = EI (dk dk^T + kappa d2k)
      const M2 haa = w * (dk_da * dk_da.transpose() + kappa * kaa);
      const M2 hab = w * (dk_da * dk_db.transpose() + kappa * kab);
      const M2 hbb = w * (dk_db * dk_db.transpose());
      const M2 hba = hab.transpose();
      for (int k = 0; k < 4; ++k)
        for (int m = k; m < 4; ++m)
          stiffness->template block<2, 2>(2 * k, 2 * m) += (ds[k] * ds[m]) * haa + (ds[k] * d2s[m]) * hab +
                                                           (d2s[k] * ds[m]) * hba + (d2s[k] * d2s[m]) * hbb;
    }
  }
  if (stiffness)
    for (int k = 1; k < 4; ++k)
      for (int m = 0; m < k; ++m)
        stiffness->template block<2, 2>(2 * k, 2 * m) = stiffness->template block<2, 2>(2 * m, 2 * k).transpose();
}

#define FLEXID_INSTANTIATE(T)                                             \
  template T BeamElement::strain_energy<T>(const Vector8<T>&) const;      \
  template void BeamElement::elastic_forces<T>(const Vector8<T>&, Vector8<T>*, Matrix8<T>*) const;
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
