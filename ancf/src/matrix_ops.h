// The few operations generic structure code needs on a model's Matrix type (banded or sparse).
// Internal to ancf.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flexid/ancf/banded_matrix.h"

namespace flexid::ancf::matrix_ops {

inline Eigen::MatrixXd times(const BandedMatrix& m, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd y(x.rows(), x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    Eigen::VectorXd xc = x.col(c), yc;
    m.multiply(xc, yc);
    y.col(c) = yc;
  }
  return y;
}
inline Eigen::MatrixXd times(const Eigen::SparseMatrix<double>& m, const Eigen::MatrixXd& x) { return m * x; }

inline Eigen::MatrixXd dense(const BandedMatrix& m) { return m.to_dense(); }
inline Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& m) { return Eigen::MatrixXd(m); }

}  // namespace flexid::ancf::matrix_ops
