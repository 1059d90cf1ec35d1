// Kernels shared by the plate element's .cc files: strain samples, shape-row products, the
// scatter of point gradients and Hessians to the element's 48 coordinates. Internal to ancf.
#pragma once

#include "flexid/ancf/plate_element.h"

namespace flexid::ancf::plate_kernels {

template <typename T>
inline T sample_strain(int kind, const Vec3<T>& r1, const Vec3<T>& r2) {
  return kind == 0 ? 0.5 * (r1.squaredNorm() - 1.0) : (kind == 1 ? 0.5 * (r2.squaredNorm() - 1.0) : 0.5 * r1.dot(r2));
}

template <typename T>
inline Vec3<T> combine_slopes(const Eigen::Matrix<double, 2, 16>& s, int row, const Vector48<T>& e) {
  Vec3<T> r = Vec3<T>::Zero();
  for (int m = 0; m < 16; ++m)
    for (int c = 0; c < 3; ++c) r[c] += s(row, m) * e[3 * m + c];
  return r;
}

/// forces_m += sum_k s(row0 + k, m) grad_k for the K variables x_k = sum_m s(row0 + k, m) e_m.
template <typename T, int K>
inline void scatter_forces(const PlateElement::Shape& s, int row0, const Eigen::Matrix<T, 3 * K, 1>& grad, Vector48<T>* f) {
  for (int m = 0; m < 16; ++m)
    for (int k = 0; k < K; ++k) {
      const double c = s(row0 + k, m);
      for (int i = 0; i < 3; ++i) (*f)[3 * m + i] += c * grad[3 * k + i];
    }
}

/// K_(3m+c, 3n+d) += sum_ab s(a, m) H(3a+c, 3b+d) s(b, n): the Hessian in x pulled back to e.
template <typename T, int K>
inline void scatter_stiffness(const PlateElement::Shape& s, int row0, const Eigen::Matrix<T, 3 * K, 3 * K>& H, MatrixXT<T>* out) {
  const Eigen::Matrix<double, K, 16> C = s.template block<K, 16>(row0, 0);
  if constexpr (kIsPlainScalar<T>) {
    // Fixed-size products per component pair (c, d), the upper pairs only (H is symmetric).
    for (int c = 0; c < 3; ++c)
      for (int d = c; d < 3; ++d) {
        Eigen::Matrix<double, K, K> Hcd;
        for (int a = 0; a < K; ++a)
          for (int b = 0; b < K; ++b) Hcd(a, b) = H(3 * a + c, 3 * b + d);
        const Eigen::Matrix<double, K, 16> HC = Hcd * C;
        const Eigen::Matrix<double, 16, 16> Kcd = C.transpose() * HC;
        for (int n = 0; n < 16; ++n)
          for (int m = 0; m < 16; ++m) {
            (*out)(3 * m + c, 3 * n + d) += Kcd(m, n);
            if (d != c) (*out)(3 * n + d, 3 * m + c) += Kcd(m, n);
          }
      }
    return;
  }
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      Eigen::Matrix<T, K, 16> tmp;  // tmp(a, n) = sum_b H(3a+c, 3b+d) C(b, n)
      for (int a = 0; a < K; ++a)
        for (int n = 0; n < 16; ++n) {
          T v(0.0);
          for (int b = 0; b < K; ++b) v += H(3 * a + c, 3 * b + d) * C(b, n);
          tmp(a, n) = v;
        }
      for (int m = 0; m < 16; ++m)
        for (int n = 0; n < 16; ++n) {
          T v(0.0);
          for (int a = 0; a < K; ++a) v += C(a, m) * tmp(a, n);
          (*out)(3 * m + c, 3 * n + d) += v;
        }
    }
}

// The lower triangle of a component-major tangent (index 16 c + m) to the full dof-major one (3 m + c).
inline void to_dof_major(const PlateElement::Matrix48& K, PlateElement::Matrix48* out) {
  for (int j = 0; j < 48; ++j)
    for (int i = j; i < 48; ++i) {
      const int oi = 3 * (i % 16) + i / 16, oj = 3 * (j % 16) + j / 16;
      (*out)(oi, oj) = K(i, j);
      (*out)(oj, oi) = K(i, j);
    }
}

/// The bending energy's kinematics at one point of x = (r_1, r_2, r_11, r_22, r_12): n = r_1 x r_2,
/// the curvatures kappa_c = b_c . n / |n|^3 (b = r_11, r_22, r_12) and their gradient G = d kappa / dx
/// (15 x 3): r_1 -> r_2 x phi_c, r_2 -> phi_c x r_1, b_c -> n / |n|^3, with
/// phi_c = d kappa_c / dn = b_c / |n|^3 - 3 kappa_c n / |n|^2.
template <typename T>
struct Curvature {
  Vec3<T> n, kappa;
  T nn, inv3, inv5;  // |n|^2, |n|^-3, |n|^-5
  Eigen::Matrix<T, 15, 3> G;
};
template <typename T>
Curvature<T> curvature_at(const Vec3<T> (&x)[5]) {
  using std::sqrt;
  Curvature<T> c;
  c.n = PlateElement::cross(x[0], x[1]);
  c.nn = c.n.squaredNorm();
  c.inv3 = 1.0 / (c.nn * sqrt(c.nn));
  c.inv5 = c.inv3 / c.nn;
  for (int i = 0; i < 3; ++i) c.kappa[i] = x[2 + i].dot(c.n) * c.inv3;
  c.G.setZero();
  for (int i = 0; i < 3; ++i) {
    const Vec3<T> phi = c.inv3 * x[2 + i] - (3.0 * c.kappa[i] / c.nn) * c.n;
    c.G.template block<3, 1>(0, i) = PlateElement::cross(x[1], phi);
    c.G.template block<3, 1>(3, i) = PlateElement::cross(phi, x[0]);
    c.G.template block<3, 1>(6 + 3 * i, i) = c.inv3 * c.n;
  }
  return c;
}

/// H += sum_c M_c d2 kappa_c / dx2 for the moments M (the Hessian's part from the curvatures'
/// second derivatives): with B = sum_c M_c b_c, s = B . n,
///   d2/dn2 = -3 (B n^T + n B^T) / |n|^5 - 3 s I / |n|^5 + 15 s n n^T / |n|^7,
///   d/dn = B / |n|^3 - 3 s n / |n|^5,  d2/db_c dn = M_c (I / |n|^3 - 3 n n^T / |n|^5),
/// and n = r_1 x r_2: dn/dr_1 = -[r_2]x, dn/dr_2 = [r_1]x, d2(g . n)/dr_1 dr_2 = -[g]x.
template <typename T>
void add_curvature_hessian(const Vec3<T> (&x)[5], const Curvature<T>& c, const Vec3<T>& M,
                           Eigen::Matrix<T, 15, 15>* H) {
  using M3 = Eigen::Matrix<T, 3, 3>;
  const Vec3<T>& n = c.n;
  const Vec3<T> B = M[0] * x[2] + M[1] * x[3] + M[2] * x[4];
  const T s = B.dot(n), inv7 = c.inv5 / c.nn;
  M3 Phi = (-3.0 * c.inv5) * (B * n.transpose() + n * B.transpose()) + (15.0 * s * inv7) * (n * n.transpose());
  Phi.diagonal().array() -= 3.0 * s * c.inv5;
  const Vec3<T> gn = c.inv3 * B - (3.0 * s * c.inv5) * n;
  M3 P = (-3.0 * c.inv5) * (n * n.transpose());
  P.diagonal().array() += c.inv3;
  const M3 D1 = -PlateElement::skew(x[1]), D2 = PlateElement::skew(x[0]);
  const M3 PD1 = P * D1, PD2 = P * D2;
  H->template block<3, 3>(0, 0) += D1.transpose() * Phi * D1;
  H->template block<3, 3>(3, 3) += D2.transpose() * Phi * D2;
  const M3 h12 = D1.transpose() * Phi * D2 - PlateElement::skew(gn);
  H->template block<3, 3>(0, 3) += h12;
  H->template block<3, 3>(3, 0) += h12.transpose();
  for (int i = 0; i < 3; ++i) {
    const M3 hb1 = M[i] * PD1, hb2 = M[i] * PD2;
    H->template block<3, 3>(6 + 3 * i, 0) += hb1;
    H->template block<3, 3>(0, 6 + 3 * i) += hb1.transpose();
    H->template block<3, 3>(6 + 3 * i, 3) += hb2;
    H->template block<3, 3>(3, 6 + 3 * i) += hb2.transpose();
  }
}

}  // namespace flexid::ancf::plate_kernels
