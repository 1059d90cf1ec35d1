// The factorisation of a plate's iteration matrix: block-tridiagonal Cholesky, sparse LDL^T fallback.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace flexid::ancf {

/// The factorisation of a symmetric iteration matrix. A plate's matrix is block tridiagonal (the
/// nodes of one row across the width form a block: an element couples two neighbouring rows), so
/// it is factorised as A = L L^T block by block with dense Cholesky kernels (Eigen's LLT): O(n b^2)
/// for blocks of b = 12 (ny + 1) coordinates, 3-4 times faster than a general sparse LDL^T at the
/// paper's 4 x 2 mesh. The block size is found from the pattern at the first factorisation (the
/// smallest divisor of n for which the pattern is block tridiagonal). A matrix that is not positive
/// definite there (statics near a limit point) or not block tridiagonal falls back to Eigen's
/// SimplicialLDLT (AMD ordering), whose pattern is analysed once and reused.
class PlateSolver {
 public:
  bool factorize(const Eigen::SparseMatrix<double>& a);
  void solve_in_place(Eigen::VectorXd& b) const;
  void solve_in_place(Eigen::MatrixXd& b) const;
  /// A copy of the block factorisation, for solves elsewhere while this one is refactorised; null
  /// when the sparse LDL^T is in use (Eigen's is not copyable).
  std::shared_ptr<const PlateSolver> snapshot() const;
  /// The memory the block factorisation holds [bytes].
  size_t memory_bytes() const;
  /// The block size in use (0 before the first factorisation or when the sparse LDL^T is in use).
  int block_size() const { return blocks_valid_ ? block_ : 0; }

 private:
  bool factorize_blocks(const Eigen::SparseMatrix<double>& a);
  template <typename Rhs>
  void solve_blocks(Rhs& b) const;

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  bool analysed_ = false, ldlt_analysed_ = false, use_blocks_ = false, blocks_valid_ = false;
  int block_ = 0, blocks_ = 0;
  std::vector<Eigen::MatrixXd> diag_;  // L_kk (lower triangles)
  std::vector<Eigen::MatrixXd> sub_;   // L_(k+1)k
};

}  // namespace flexid::ancf
