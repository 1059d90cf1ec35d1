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
  using std::sqrt;
  using M3 = Eigen::Matrix<T, 3, 3>;
  using V3 = Vec3<T>;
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
    plate_kernels::scatter_forces<T, 5>(g.s, 1, grad, forces);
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
      plate_kernels::scatter_stiffness<T, 5>(g.s, 1, H, stiffness);
    }
  }
}

#define FLEXID_INSTANTIATE(T) \
  template void PlateElement::elastic_forces<T>(const Vector48<T>&, Vector48<T>*, MatrixXT<T>*) const;
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
