#include "flexid/ancf/plate_solver.h"

#include <algorithm>

#include <Eigen/Cholesky>

namespace flexid::ancf {

std::shared_ptr<const PlateSolver> PlateSolver::snapshot() const {
  if (!blocks_valid_) return nullptr;
  auto s = std::make_shared<PlateSolver>();
  s->analysed_ = analysed_;
  s->use_blocks_ = use_blocks_;
  s->blocks_valid_ = true;
  s->block_ = block_;
  s->blocks_ = blocks_;
  s->diag_ = diag_;
  s->sub_ = sub_;
  return s;
}

size_t PlateSolver::memory_bytes() const {
  size_t n = 0;
  for (const Eigen::MatrixXd& m : diag_) n += static_cast<size_t>(m.size());
  for (const Eigen::MatrixXd& m : sub_) n += static_cast<size_t>(m.size());
  return sizeof(*this) + n * sizeof(double);
}

bool PlateSolver::factorize(const Eigen::SparseMatrix<double>& a) {
  if (!analysed_) {
    analysed_ = true;
    // The smallest block size b (a divisor of n) for which every entry lies in a diagonal or a
    // neighbouring block.
    const int n = static_cast<int>(a.rows());
    for (int b = 1; b < n && !use_blocks_; ++b) {
      if (n % b != 0 || 3 * b > 2 * n) continue;  // at least 2 blocks, and fewer than a dense matrix
      bool ok = true;
      for (int j = 0; j < a.outerSize() && ok; ++j)
        for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it)
          if (std::abs(static_cast<int>(it.row()) / b - j / b) > 1) {
            ok = false;
            break;
          }
      if (ok) {
        use_blocks_ = true;
        block_ = b;
        blocks_ = n / b;
      }
    }
  }
  if (use_blocks_ && factorize_blocks(a)) {
    blocks_valid_ = true;
    return true;
  }
  blocks_valid_ = false;
  if (!ldlt_analysed_) {
    ldlt_.analyzePattern(a);
    ldlt_analysed_ = true;
  }
  ldlt_.factorize(a);
  return ldlt_.info() == Eigen::Success;
}

bool PlateSolver::factorize_blocks(const Eigen::SparseMatrix<double>& a) {
  const int b = block_;
  diag_.resize(blocks_);
  sub_.resize(blocks_ - 1);
  for (Eigen::MatrixXd& d : diag_) d.setZero(b, b);
  for (Eigen::MatrixXd& d : sub_) d.setZero(b, b);
  // The lower triangle of A into its blocks: in column j, the entries from the diagonal to the end
  // of j's block row go to the diagonal block, the rest to the one below (rows are sorted).
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  for (int j = 0; j < a.outerSize(); ++j) {
    const int kj = j / b, jl = j - kj * b, end_of_block = (kj + 1) * b;
    const int* first = std::lower_bound(inner + outer[j], inner + outer[j + 1], j);
    const int* split = std::lower_bound(first, inner + outer[j + 1], end_of_block);
    double* d = diag_[kj].col(jl).data() - kj * b;  // indexed by the global row
    for (const int* r = first; r != split; ++r) d[*r] = value[r - inner];
    const int* end = inner + outer[j + 1];
    if (split == end) continue;
    if (kj + 1 >= blocks_ || end[-1] >= end_of_block + b) return false;  // not block tridiagonal
    double* sb = sub_[kj].col(jl).data() - end_of_block;
    for (const int* r = split; r != end; ++r) sb[*r] = value[r - inner];
  }
  // A_kk - L_k(k-1) L_k(k-1)^T = L_kk L_kk^T,  L_(k+1)k = A_(k+1)k L_kk^-T.
  for (int k = 0; k < blocks_; ++k) {
    if (k > 0) diag_[k].selfadjointView<Eigen::Lower>().rankUpdate(sub_[k - 1], -1.0);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(diag_[k]);
    if (llt.info() != Eigen::Success) return false;
    if (k + 1 < blocks_)
      diag_[k].triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(sub_[k]);
  }
  return true;
}

template <typename Rhs>
void PlateSolver::solve_blocks(Rhs& x) const {
  const int b = block_;
  // L y = x, then L^T x = y, block by block.
  for (int k = 0; k < blocks_; ++k) {
    auto xk = x.middleRows(k * b, b);
    if (k > 0) xk.noalias() -= sub_[k - 1] * x.middleRows((k - 1) * b, b);
    diag_[k].triangularView<Eigen::Lower>().solveInPlace(xk);
  }
  for (int k = blocks_ - 1; k >= 0; --k) {
    auto xk = x.middleRows(k * b, b);
    if (k + 1 < blocks_) xk.noalias() -= sub_[k].transpose() * x.middleRows((k + 1) * b, b);
    diag_[k].triangularView<Eigen::Lower>().transpose().solveInPlace(xk);
  }
}

void PlateSolver::solve_in_place(Eigen::VectorXd& b) const {
  if (blocks_valid_) {
    solve_blocks(b);
  } else {
    b = ldlt_.solve(b).eval();
  }
}
void PlateSolver::solve_in_place(Eigen::MatrixXd& b) const {
  if (blocks_valid_) {
    solve_blocks(b);
  } else {
    b = ldlt_.solve(b).eval();
  }
}

}  // namespace flexid::ancf
