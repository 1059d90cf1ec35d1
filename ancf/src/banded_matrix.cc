#include "flexid/ancf/banded_matrix.h"

#include <lapacke.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace flexid::ancf {

BandedMatrix::BandedMatrix(int n, int kl, int ku)
    : n_(n), kl_(kl), ku_(ku), ld_(2 * kl + ku + 1), ab_(static_cast<size_t>(n) * (2 * kl + ku + 1), 0.0) {
  if (n < 1 || kl < 0 || ku < 0) throw std::invalid_argument("BandedMatrix: bad shape");
}

void BandedMatrix::set_zero() { std::fill(ab_.begin(), ab_.end(), 0.0); }

void BandedMatrix::assign_scaled(const BandedMatrix& other, double s) {
  if (other.n_ != n_ || other.kl_ != kl_ || other.ku_ != ku_) throw std::invalid_argument("BandedMatrix: shapes differ");
  for (size_t k = 0; k < ab_.size(); ++k) ab_[k] = s * other.ab_[k];
}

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

namespace {
// Narrow bands (the cantilever's 7/7) are faster with these loops than with LAPACK's dgbtrf/dgbtrs,
// whose per-call and per-column BLAS overhead dominates at n = 32; wide bands (a plate) use LAPACK.
constexpr int kOwnKernelMaxBand = 24;
}  // namespace

namespace {
// Banded Cholesky on columns stored contiguously (diagonal first, w = kl + 1 entries each); KL > 0
// fixes the bandwidth at compile time (unrolled loops) for all but the last kl columns.
template <int KL>
bool cholesky_columns(double* chol, int n, int kl_runtime) {
  const int kl = KL > 0 ? KL : kl_runtime, w = kl + 1;
  for (int j = 0; j < n; ++j) {
    double* cj = chol + static_cast<size_t>(j) * w;
    const double d = cj[0];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double inv = 1.0 / std::sqrt(d);
    cj[0] = inv;  // stored inverted: the solves multiply
    if (KL > 0 && j + KL < n) {
      for (int i = 1; i <= KL; ++i) cj[i] *= inv;
      for (int k = 1; k <= KL; ++k) {
        double* ck = chol + static_cast<size_t>(j + k) * w;
        const double lk = cj[k];
        for (int i = k; i <= KL; ++i) ck[i - k] -= cj[i] * lk;
      }
    } else {
      const int m = std::min(kl, n - 1 - j);
      for (int i = 1; i <= m; ++i) cj[i] *= inv;
      for (int k = 1; k <= m; ++k) {
        double* ck = chol + static_cast<size_t>(j + k) * w;
        const double lk = cj[k];
        for (int i = k; i <= m; ++i) ck[i - k] -= cj[i] * lk;
      }
    }
  }
  return true;
}

template <int KL, int C>
void cholesky_solve(const double* chol, int n, int kl_runtime, double* b, int ldb) {
  // The diagonal is stored as 1 / l_jj, and the back substitution's sum runs as two chains, the
  // newest x[j + 1] last: a solve of n = 32 is bound by its latency, not by its 450 multiply-adds.
  // C right-hand sides (a ceres::Jet's value and derivative parts) go through together, C times the
  // independent chains; each column takes exactly the operations of a solve of its own.
  const int kl = KL > 0 ? KL : kl_runtime, w = kl + 1;
  double* x[C];
  for (int c = 0; c < C; ++c) x[c] = b + static_cast<size_t>(c) * ldb;
  for (int j = 0; j < n; ++j) {  // L y = b
    const double* cj = chol + static_cast<size_t>(j) * w;
    double yj[C];
    for (int c = 0; c < C; ++c) {
      yj[c] = x[c][j] * cj[0];
      x[c][j] = yj[c];
    }
    const int m = KL > 0 && j + KL < n ? KL : std::min(kl, n - 1 - j);
    for (int i = 1; i <= m; ++i)
      for (int c = 0; c < C; ++c) x[c][j + i] -= cj[i] * yj[c];
  }
  for (int j = n - 1; j >= 0; --j) {  // L^T x = y
    const double* cj = chol + static_cast<size_t>(j) * w;
    const int m = KL > 0 && j + KL < n ? KL : std::min(kl, n - 1 - j);
    double s0[C], s1[C];
    for (int c = 0; c < C; ++c) {
      s0[c] = x[c][j];
      s1[c] = 0.0;
    }
    int i = m;
    for (; i >= 2; i -= 2) {
      for (int c = 0; c < C; ++c) {
        s1[c] += cj[i] * x[c][j + i];
        s0[c] -= cj[i - 1] * x[c][j + i - 1];
      }
    }
    if (i == 1)
      for (int c = 0; c < C; ++c) s0[c] -= cj[1] * x[c][j + 1];
    for (int c = 0; c < C; ++c) x[c][j] = (s0[c] - s1[c]) * cj[0];
  }
}

// Columns [0, columns) of b, three, two or one at a time.
template <int KL>
void cholesky_solve_all(const double* chol, int n, int kl, double* b, int ldb, int columns) {
  int c = 0;
  for (; c + 3 <= columns; c += 3) cholesky_solve<KL, 3>(chol, n, kl, b + static_cast<size_t>(c) * ldb, ldb);
  if (columns - c == 2) cholesky_solve<KL, 2>(chol, n, kl, b + static_cast<size_t>(c) * ldb, ldb);
  if (columns - c == 1) cholesky_solve<KL, 1>(chol, n, kl, b + static_cast<size_t>(c) * ldb, ldb);
}

}  // namespace

bool BandedLU::factorize_cholesky(const BandedMatrix& a) {
  // A symmetric positive definite matrix (the iteration matrix M + c_d D + c_k K of a dynamic step,
  // the stiffness at a stable equilibrium) is factorised as L L^T, a quarter of the LU's work and
  // no pivoting. Symmetry is checked to round-off while the lower band is copied.
  const int n = a.n_, kl = a.kl_, w = kl + 1, ld = a.ld_, kv = a.kl_ + a.ku_;
  chol_.resize(static_cast<size_t>(n) * w);
  const double* ab = a.ab_.data();
  for (int j = 0; j < n; ++j) {
    const double* col = ab + static_cast<size_t>(j) * ld + kv;  // a(j + r, j) = col[r]
    double* cj = &chol_[static_cast<size_t>(j) * w];
    const int m = std::min(kl, n - 1 - j);
    cj[0] = col[0];
    for (int r = 1; r <= m; ++r) {
      const double x = col[r], y = ab[static_cast<size_t>(j + r) * ld + kv - r];  // a(j, j + r)
      if (std::abs(x - y) > 1e-12 * (std::abs(x) + std::abs(y))) return false;
      cj[r] = x;
    }
    for (int r = m + 1; r <= kl; ++r) cj[r] = 0.0;
  }
  return kl == 7 ? cholesky_columns<7>(chol_.data(), n, kl) : cholesky_columns<0>(chol_.data(), n, kl);
}

bool BandedLU::factorize(const BandedMatrix& a) {
  n_chol_ = a.n_;
  kl_chol_ = a.kl_;
  if (a.kl_ == a.ku_ && a.kl_ + a.ku_ <= kOwnKernelMaxBand && factorize_cholesky(a)) {
    cholesky_ = true;
    valid_ = true;
    return true;
  }
  cholesky_ = false;
  lu_ = a;
  ipiv_.assign(a.n_, 0);
  if (a.kl_ + a.ku_ > kOwnKernelMaxBand) {
    const lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, a.n_, a.n_, a.kl_, a.ku_, lu_.ab_.data(), a.ld_,
                                                ipiv_.data());
    valid_ = info == 0;
    return valid_;
  }
  // LU with partial pivoting on LAPACK's band storage, the algorithm of dgbtf2 (0-based).
  const int n = a.n_, kl = a.kl_, ku = a.ku_, kv = kl + ku, ld = a.ld_;
  double* ab = lu_.ab_.data();
  auto at = [ab, ld, kv](int i, int j) -> double& { return ab[static_cast<size_t>(j) * ld + (kv + i - j)]; };
  for (int j = 0; j < n; ++j)  // the fill-in rows start at zero
    for (int r = 0; r < kl; ++r) ab[static_cast<size_t>(j) * ld + r] = 0.0;
  int ju = 0;
  for (int j = 0; j < n; ++j) {
    const int km = std::min(kl, n - 1 - j);
    int jp = 0;
    double best = std::abs(at(j, j));
    for (int i = 1; i <= km; ++i)
      if (std::abs(at(j + i, j)) > best) {
        best = std::abs(at(j + i, j));
        jp = i;
      }
    ipiv_[j] = j + jp;
    if (!(best > 0.0) || !std::isfinite(best)) {
      valid_ = false;
      return false;
    }
    ju = std::max(ju, std::min(j + ku + jp, n - 1));
    if (jp != 0)
      for (int c = j; c <= ju; ++c) std::swap(at(j, c), at(j + jp, c));
    if (km > 0) {
      const double inv = 1.0 / at(j, j);
      double* lcol = &at(j + 1, j);  // the multipliers are contiguous in column j
      for (int i = 0; i < km; ++i) lcol[i] *= inv;
      for (int c = j + 1; c <= ju; ++c) {
        const double u = at(j, c);
        if (u == 0.0) continue;
        double* col = &at(j + 1, c);
        for (int i = 0; i < km; ++i) col[i] -= lcol[i] * u;
      }
    }
  }
  valid_ = true;
  return true;
}

void BandedLU::solve_columns(double* b, int ldb, int columns) const {
  if (cholesky_) {
    if (kl_chol_ == 7) {
      cholesky_solve_all<7>(chol_.data(), n_chol_, kl_chol_, b, ldb, columns);
    } else {
      cholesky_solve_all<0>(chol_.data(), n_chol_, kl_chol_, b, ldb, columns);
    }
    return;
  }
  const int n = lu_.n_, kl = lu_.kl_, ku = lu_.ku_, kv = kl + ku, ld = lu_.ld_;
  if (kl + ku > kOwnKernelMaxBand) {
    LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', n, kl, ku, columns, lu_.ab_.data(), ld, ipiv_.data(), b, ldb);
    return;
  }
  const double* ab = lu_.ab_.data();
  auto at = [ab, ld, kv](int i, int j) { return ab[static_cast<size_t>(j) * ld + (kv + i - j)]; };
  for (int c = 0; c < columns; ++c) {
    double* x = b + static_cast<size_t>(c) * ldb;
    for (int j = 0; j < n - 1; ++j) {
      const int lm = std::min(kl, n - 1 - j);
      const int l = ipiv_[j];
      if (l != j) std::swap(x[l], x[j]);
      const double xj = x[j];
      if (xj == 0.0) continue;
      const double* lcol = ab + static_cast<size_t>(j) * ld + kv + 1;
      for (int i = 0; i < lm; ++i) x[j + 1 + i] -= lcol[i] * xj;
    }
    for (int j = n - 1; j >= 0; --j) {
      const double xj = x[j] / at(j, j);
      x[j] = xj;
      if (xj == 0.0) continue;
      const int i0 = std::max(0, j - kv);
      const double* ucol = ab + static_cast<size_t>(j) * ld + kv - (j - i0);
      for (int i = i0; i < j; ++i) x[i] -= ucol[i - i0] * xj;
    }
  }
}

void BandedLU::solve_in_place(Eigen::MatrixXd& b) const {
  if (!valid_) throw std::logic_error("BandedLU: solve without a valid factorisation");
  solve_columns(b.data(), static_cast<int>(b.rows()), static_cast<int>(b.cols()));
}

void BandedLU::solve_in_place(Eigen::VectorXd& b) const {
  if (!valid_) throw std::logic_error("BandedLU: solve without a valid factorisation");
  solve_columns(b.data(), static_cast<int>(b.rows()), 1);
}

}  // namespace flexid::ancf
