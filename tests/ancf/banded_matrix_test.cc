// The banded factorisations' solves against Eigen's dense ones: the symmetric positive definite
// band (Cholesky; the kernel for bandwidth 7 and the general one) and the general band (LU with
// partial pivoting), with 1 to 7 right-hand sides (a ceres::Jet's value and derivative columns go
// through three at a time). Tolerance 1e-12 relative: the matrices are well conditioned (diagonally
// dominant), so both solves are accurate to a few ulps times n.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "flexid/ancf/banded_matrix.h"

namespace flexid::ancf {
namespace {

BandedMatrix random_band(int n, int kl, int ku, bool symmetric, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BandedMatrix a(n, kl, ku);
  a.set_zero();
  for (int j = 0; j < n; ++j)
    for (int i = std::max(0, j - ku); i <= std::min(n - 1, j + kl); ++i) a(i, j) = u(rng);
  if (symmetric)
    for (int j = 0; j < n; ++j)
      for (int i = j + 1; i <= std::min(n - 1, j + kl); ++i) a(j, i) = a(i, j);
  for (int i = 0; i < n; ++i) a(i, i) = 2.0 * (kl + ku + 1) + std::abs(a(i, i));  // diagonally dominant
  return a;
}

void expect_solves_like_dense(const BandedMatrix& a, unsigned seed) {
  BandedLU lu;
  ASSERT_TRUE(lu.factorize(a));
  const Eigen::MatrixXd dense = a.to_dense();
  for (int columns = 1; columns <= 7; ++columns) {
    std::mt19937 rng(seed + columns);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd b(a.size(), columns);
    for (Eigen::Index k = 0; k < b.size(); ++k) b.data()[k] = u(rng);
    const Eigen::MatrixXd expected = dense.partialPivLu().solve(b);
    Eigen::MatrixXd x = b;
    lu.solve_in_place(x);
    EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff()) << columns << " columns";
    if (columns == 1) {
      Eigen::VectorXd v = b.col(0);
      lu.solve_in_place(v);
      EXPECT_LT((v - expected.col(0)).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
    }
  }
}

TEST(BandedLU, SymmetricBandOfSevenSolvesLikeDense) { expect_solves_like_dense(random_band(32, 7, 7, true, 1), 10); }

TEST(BandedLU, SymmetricBandOfThreeSolvesLikeDense) { expect_solves_like_dense(random_band(20, 3, 3, true, 2), 20); }

TEST(BandedLU, GeneralBandSolvesLikeDense) { expect_solves_like_dense(random_band(24, 4, 2, false, 3), 30); }

}  // namespace
}  // namespace flexid::ancf
