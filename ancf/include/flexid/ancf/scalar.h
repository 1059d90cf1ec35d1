// The scalar types ancf's templated code runs on: double, and dual numbers with a value part `a`
// and a derivative vector `v` (ceres::Jet<double, N>), without ancf depending on Ceres.
#pragma once

#include <cmath>
#include <type_traits>

#include <Eigen/Core>

namespace flexid::ancf {

template <typename T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

template <typename T>
inline constexpr bool kIsPlainScalar = std::is_arithmetic_v<T>;

/// Number of derivative parts carried by T: 0 for double, N for ceres::Jet<double, N>.
template <typename T>
constexpr int derivative_count() {
  if constexpr (kIsPlainScalar<T>) {
    return 0;
  } else {
    return decltype(T().v)::RowsAtCompileTime;
  }
}

/// The value part of x.
template <typename T>
double value_of(const T& x) {
  if constexpr (kIsPlainScalar<T>) {
    return static_cast<double>(x);
  } else {
    return x.a;
  }
}

/// Part k of x: part 0 is the value, parts 1..N the derivatives.
template <typename T>
double part_of(const T& x, int k) {
  if constexpr (kIsPlainScalar<T>) {
    return static_cast<double>(x);
  } else {
    return k == 0 ? x.a : x.v[k - 1];
  }
}

/// Sets part k of x (see part_of).
template <typename T>
void set_part(T& x, int k, double p) {
  if constexpr (kIsPlainScalar<T>) {
    x = p;
  } else {
    if (k == 0) {
      x.a = p;
    } else {
      x.v[k - 1] = p;
    }
  }
}

/// True when the value and every derivative of x are finite.
template <typename T>
bool all_finite(const T& x) {
  if constexpr (kIsPlainScalar<T>) {
    return std::isfinite(x);
  } else {
    return std::isfinite(x.a) && x.v.allFinite();
  }
}

/// True when x is exactly zero, derivatives included (a term multiplied by it can be skipped).
template <typename T>
bool is_exactly_zero(const T& x) {
  if constexpr (kIsPlainScalar<T>) {
    return x == 0;
  } else {
    return x.a == 0 && (x.v.array() == 0).all();
  }
}

/// The largest |part| over the value and the derivatives of x.
template <typename T>
double max_abs_part(const T& x) {
  if constexpr (kIsPlainScalar<T>) {
    return std::abs(static_cast<double>(x));
  } else {
    return std::max(std::abs(x.a), x.v.size() ? x.v.cwiseAbs().maxCoeff() : 0.0);
  }
}

/// The value parts of a vector.
template <typename T>
Eigen::VectorXd values_of(const VectorX<T>& x) {
  Eigen::VectorXd out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = value_of(x[i]);
  return out;
}

/// The parts of a vector as the columns of a matrix (column 0 the values), for solving a
/// linear system with a T right-hand side by one factorisation and 1 + N right-hand sides.
template <typename T>
Eigen::MatrixXd parts_of(const VectorX<T>& x) {
  const int n = 1 + derivative_count<T>();
  Eigen::MatrixXd out(x.size(), n);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    for (int k = 0; k < n; ++k) out(i, k) = part_of(x[i], k);
  return out;
}

/// The inverse of parts_of.
template <typename T>
VectorX<T> from_parts(const Eigen::MatrixXd& parts) {
  VectorX<T> out(parts.rows());
  for (Eigen::Index i = 0; i < parts.rows(); ++i) {
    T xi(0.0);
    for (int k = 0; k <= derivative_count<T>(); ++k) set_part(xi, k, parts(i, k));
    out[i] = xi;
  }
  return out;
}

}  // namespace flexid::ancf
