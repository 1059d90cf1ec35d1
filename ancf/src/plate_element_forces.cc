// The plate element's elastic forces and tangent stiffness on any scalar: the double path
// (split_forces, plate_element_split.cc) for double, the generic equations for a Jet.
#include <cmath>
#include <vector>

#include "flexid/ancf/plate_element.h"
#include "plate_element_kernels.h"
#include "scalar_instantiation.h"

namespace flexid::ancf {

using plate_kernels::combine_slopes;
using plate_kernels::sample_strain;

template <typename T>
void PlateElement::elastic_forces(const Vector48<T>& e, Vector48<T>* forces, MatrixXT<T>* stiffness) const {
  if constexpr (kIsPlainScalar<T>) {
    if (!stiffness) {
      split_forces(e, forces, nullptr, nullptr);
      return;
    }
    Matrix48 K;
    split_forces(e, forces, &K, &K);
    *stiffness = K;
  } else {
    forces->setZero();
    if (stiffness) stiffness->setZero(48, 48);
    add_membrane_forces(e, forces, stiffness);
    add_bending_forces(e, forces, stiffness);
  }
}

// Membrane part: psi = 1/2 z^T Qm z over the strain samples z (see PlateIntegration).
template <typename T>
void PlateElement::add_membrane_forces(const Vector48<T>& e, Vector48<T>* forces, MatrixXT<T>* stiffness) const {
  const int ns = static_cast<int>(samples_.size());
  VectorX<T> z(ns);
  std::vector<Vec3<T>> r1(ns), r2(ns);
  for (int i = 0; i < ns; ++i) {
    r1[i] = combine_slopes(samples_[i].s, 0, e);
    r2[i] = combine_slopes(samples_[i].s, 1, e);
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
template <typename T>
void PlateElement::add_bending_forces(const Vector48<T>& e, Vector48<T>* forces, MatrixXT<T>* stiffness) const {
  using V3 = Vec3<T>;
  for (const Point& g : bending_) {
    V3 x[5];
    for (int k = 0; k < 5; ++k) x[k] = combine(g.s, 1 + k, e);
    const plate_kernels::Curvature<T> c = plate_kernels::curvature_at(x);
    V3 Mv;
    for (int i = 0; i < 3; ++i)
      Mv[i] = g.w * (bend_(i, 0) * c.kappa[0] + bend_(i, 1) * c.kappa[1] + bend_(i, 2) * c.kappa[2]);
    const Eigen::Matrix<T, 15, 1> grad = c.G * Mv;
    plate_kernels::scatter_forces<T, 5>(g.s, 1, grad, forces);
    if (!stiffness) continue;
    Eigen::Matrix<T, 15, 3> GD;
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 3; ++j)
        GD(i, j) = g.w * (c.G(i, 0) * bend_(0, j) + c.G(i, 1) * bend_(1, j) + c.G(i, 2) * bend_(2, j));
    Eigen::Matrix<T, 15, 15> H = GD * c.G.transpose();
    plate_kernels::add_curvature_hessian(x, c, Mv, &H);
    plate_kernels::scatter_stiffness<T, 5>(g.s, 1, H, stiffness);
  }
}

#define FLEXID_INSTANTIATE(T) \
  template void PlateElement::elastic_forces<T>(const Vector48<T>&, Vector48<T>*, MatrixXT<T>*) const;
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
