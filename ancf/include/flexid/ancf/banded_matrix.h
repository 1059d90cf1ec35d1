// A square banded matrix and its LU factorisation (LAPACK dgbtrf/dgbtrs).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace flexid::ancf {

/// An n x n matrix with kl sub- and ku super-diagonals, in LAPACK's band storage with room for the
/// fill-in of partial pivoting. Entries outside the band are zero and cannot be set.
class BandedMatrix {
 public:
  BandedMatrix() = default;
  BandedMatrix(int n, int kl, int ku);

  int size() const { return n_; }
  int lower_bandwidth() const { return kl_; }
  int upper_bandwidth() const { return ku_; }

  void set_zero();
  /// True when (i, j) lies in the band.
  bool in_band(int i, int j) const { return j - i <= ku_ && i - j <= kl_; }
  /// Entry (i, j), which must lie in the band.
  double& operator()(int i, int j) { return ab_[static_cast<size_t>(j) * ld_ + (kl_ + ku_ + i - j)]; }
  double operator()(int i, int j) const { return ab_[static_cast<size_t>(j) * ld_ + (kl_ + ku_ + i - j)]; }

  /// this = s * other, with the same shape.
  void assign_scaled(const BandedMatrix& other, double s);
  /// this += s * other, with the same shape.
  void add_scaled(const BandedMatrix& other, double s);
  /// y = this * x.
  template <typename Vec>
  void multiply(const Vec& x, Vec& y) const {
    y.setZero(n_);
    for (int j = 0; j < n_; ++j) {
      const int i0 = j - ku_ < 0 ? 0 : j - ku_, i1 = j + kl_ >= n_ ? n_ - 1 : j + kl_;
      for (int i = i0; i <= i1; ++i) y[i] += (*this)(i, j) * x[j];
    }
  }
  Eigen::MatrixXd to_dense() const;

 private:
  friend class BandedLU;
  int n_ = 0, kl_ = 0, ku_ = 0, ld_ = 0;
  std::vector<double> ab_;
};

/// Factorisation of a BandedMatrix, kept for many solves: Cholesky L L^T when the matrix is symmetric
/// positive definite and its band narrow, else LU with partial pivoting (the algorithm of LAPACK's
/// dgbtf2 for narrow bands, LAPACK dgbtrf for wide ones).
class BandedLU {
 public:
  /// Factorises a copy of a; false (and not usable) when a is singular.
  bool factorize(const BandedMatrix& a);
  bool valid() const { return valid_; }
  /// Solves A X = B in place for every column of B.
  void solve_in_place(Eigen::MatrixXd& b) const;
  void solve_in_place(Eigen::VectorXd& b) const;

 private:
  void solve_columns(double* b, int ldb, int columns) const;
  bool factorize_cholesky(const BandedMatrix& a);
  bool cholesky_ = false;
  int n_chol_ = 0, kl_chol_ = 0;
  std::vector<double> chol_;
  BandedMatrix lu_;
  std::vector<int> ipiv_;
  bool valid_ = false;
};

}  // namespace flexid::ancf
