#include "flexid/ancf/banded_matrix.h"

#include <lapacke.h>

#include <stdexcept>

namespace flexid::ancf {

BandedMatrix::BandedMatrix(int n, int kl, int ku)
    : n_(n), kl_(kl), ku_(ku), ld_(2 * kl + ku + 1), ab_(static_cast<size_t>(n) * (2 * kl + ku + 1), 0.0) {
  if (n < 1 || kl < 0 || ku < 0) throw std::invalid_argument("BandedMatrix: bad shape");
}

void BandedMatrix::set_zero() { std::fill(ab_.begin(), ab_.end(), 0.0); }

void BandedMatrix::add_scaled(const BandedMatrix& other, double s) {
  if (other.n_ != n_ || other.kl_ != kl_ || other.ku_ != ku_) throw std::invalid_argument("BandedMatrix: shapes differ");
  for (size_t k = 0; k < ab_.size(); ++k) ab_[k] += s * other.ab_[k];
}

Eigen::MatrixXd BandedMatrix::to_dense() const {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j)
      if (in_band(i, j)) d(i, j) = (*this)(i, j);
  return d;
}

bool BandedLU::factorize(const BandedMatrix& a) {
  lu_ = a;
  ipiv_.assign(a.n_, 0);
  const lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, a.n_, a.n_, a.kl_, a.ku_, lu_.ab_.data(), a.ld_,
                                              ipiv_.data());
  valid_ = info == 0;
  return valid_;
}

void BandedLU::solve_in_place(Eigen::MatrixXd& b) const {
  if (!valid_) throw std::logic_error("BandedLU: solve without a valid factorisation");
  LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', lu_.n_, lu_.kl_, lu_.ku_, static_cast<lapack_int>(b.cols()),
                      lu_.ab_.data(), lu_.ld_, ipiv_.data(), b.data(), static_cast<lapack_int>(b.rows()));
}

void BandedLU::solve_in_place(Eigen::VectorXd& b) const {
  if (!valid_) throw std::logic_error("BandedLU: solve without a valid factorisation");
  LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', lu_.n_, lu_.kl_, lu_.ku_, 1, lu_.ab_.data(), lu_.ld_, ipiv_.data(),
                      b.data(), static_cast<lapack_int>(b.rows()));
}

}  // namespace flexid::ancf
