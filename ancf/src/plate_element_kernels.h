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

}  // namespace flexid::ancf::plate_kernels
