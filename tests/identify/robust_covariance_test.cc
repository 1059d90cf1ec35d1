// The Newey-West covariance against the exact covariance of least squares under AR(1) noise:
//   Cov(beta) = (X^T X)^-1 X^T Sigma X (X^T X)^-1,  Sigma_ij = s^2 rho^|i-j| / (1 - rho^2).
#include "flexid/identify/robust_covariance.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace flexid::identify {
namespace {

// A regression on a constant, a line and a slow sinusoid over N samples (columns of unit size).
Eigen::MatrixXd design(int N) {
  Eigen::MatrixXd X(N, 3);
  for (int i = 0; i < N; ++i) {
    const double t = static_cast<double>(i) / N;
    X(i, 0) = 1.0;
    X(i, 1) = t - 0.5;
    X(i, 2) = std::sin(2 * M_PI * 7 * t);
  }
  return X;
}

// The exact covariance for AR(1) noise with innovation std s (Sigma applied in O(N^2) would be
// slow: the AR(1) autocovariance is summed lag by lag, exact to the truncation 1e-12).
Eigen::MatrixXd exact_covariance(const Eigen::MatrixXd& X, double rho, double s) {
  const int N = static_cast<int>(X.rows());
  const double var = s * s / (1 - rho * rho);
  Eigen::MatrixXd M = var * X.transpose() * X;
  double c = var;
  for (int l = 1; l < N; ++l) {
    c *= rho;
    if (std::abs(c) < 1e-12 * var) break;
    const Eigen::MatrixXd G = X.topRows(N - l).transpose() * X.bottomRows(N - l);
    M += c * (G + G.transpose());
  }
  const Eigen::MatrixXd B = (X.transpose() * X).inverse();
  return B * M * B;
}

struct Trial {
  Eigen::VectorXd robust_var, white_var, beta;
};

Trial one(const Eigen::MatrixXd& X, double rho, double s, std::mt19937_64& rng, int rows_per_sample = 1,
          Prewhitening prewhitening = Prewhitening::kNone) {
  const int N = static_cast<int>(X.rows());
  std::normal_distribution<double> g(0.0, s);
  Eigen::VectorXd e(N);
  e[0] = g(rng) / std::sqrt(1 - rho * rho);
  for (int i = 1; i < N; ++i) e[i] = rho * e[i - 1] + g(rng);
  const Eigen::VectorXd beta = (X.transpose() * X).ldlt().solve(X.transpose() * e);  // truth 0
  const Eigen::VectorXd r = X * beta - e;
  const RobustCovariance rc = newey_west_covariance(X, r, rows_per_sample, -1, prewhitening);
  const double s2 = r.squaredNorm() / (N - X.cols());
  return {rc.covariance.diagonal(), s2 * (X.transpose() * X).inverse().diagonal(), beta};
}

TEST(RobustCovariance, MatchesTheExactCovarianceUnderAr1Noise) {
  // rho 0.9: the white-noise standard errors are sqrt((1 + rho) / (1 - rho)) = 4.4 times too small.
  // The mean of 40 robust variances in [0.65, 1.1] of the exact one (the Bartlett kernel's downward
  // bias at the chosen bandwidth: ~22 %; the mean's scatter ~4 %), the white one below half of it.
  const int N = 4000;
  const double rho = 0.9, s = 1.0;
  const Eigen::MatrixXd X = design(N);
  const Eigen::VectorXd exact = exact_covariance(X, rho, s).diagonal();
  std::mt19937_64 rng(42);
  Eigen::VectorXd robust = Eigen::VectorXd::Zero(3), white = Eigen::VectorXd::Zero(3), scatter = Eigen::VectorXd::Zero(3);
  const int trials = 40;
  for (int k = 0; k < trials; ++k) {
    const Trial t = one(X, rho, s, rng);
    robust += t.robust_var / trials;
    white += t.white_var / trials;
    scatter += t.beta.cwiseAbs2() / trials;
  }
  for (int j = 0; j < 3; ++j) {
    std::printf("  column %d: exact var %.4e, robust %.4e (%.3f), white %.4e (%.3f), scatter %.4e\n", j, exact[j],
                robust[j], robust[j] / exact[j], white[j], white[j] / exact[j], scatter[j]);
    EXPECT_GT(robust[j] / exact[j], 0.65) << j;
    EXPECT_LT(robust[j] / exact[j], 1.1) << j;
    EXPECT_LT(white[j] / exact[j], 0.5) << j;
    EXPECT_NEAR(scatter[j] / exact[j], 1.0, 0.5) << j;  // the exact formula is right (40 draws: +-35 % at 2 sigma)
  }
}

TEST(RobustCovariance, PrewhitenedMatchesTheExactCovarianceUnderAr1Noise) {
  // The same draws with the residuals' AR(1) part moved into the Jacobian: the kernel's downward
  // bias goes. Bounds: the mean of 40 variances within 15 % of the exact one at rho 0.9 and 0.97
  // (the mean's own scatter ~4 %, rho's estimation bias ~(1 + 3 rho) / N in rho), where the plain
  // kernel is 22 % and ~40 % low; the plain one is checked to be lower at 0.97 (the test can fail).
  const int N = 4000;
  const Eigen::MatrixXd X = design(N);
  for (const double rho : {0.9, 0.97}) {
    const Eigen::VectorXd exact = exact_covariance(X, rho, 1.0).diagonal();
    std::mt19937_64 rng(42), rng_plain(42);
    Eigen::VectorXd pre = Eigen::VectorXd::Zero(3), plain = Eigen::VectorXd::Zero(3);
    const int trials = 40;
    for (int k = 0; k < trials; ++k) {
      pre += one(X, rho, 1.0, rng, 1, Prewhitening::kResidualAr1).robust_var / trials;
      plain += one(X, rho, 1.0, rng_plain).robust_var / trials;
    }
    for (int j = 0; j < 3; ++j) {
      std::printf("  rho %.2f column %d: prewhitened %.3f, plain %.3f of the exact variance\n", rho, j, pre[j] / exact[j],
                  plain[j] / exact[j]);
      EXPECT_NEAR(pre[j] / exact[j], 1.0, 0.15) << rho << " " << j;
      if (rho > 0.95) { EXPECT_LT(plain[j], pre[j]) << j; }
    }
  }
}

TEST(RobustCovariance, PrewhiteningLeavesWhiteNoiseAlone) {
  // White residuals: rho ~ 1/sqrt(N) = 0.016, and the plain covariance back within 10 %.
  const Eigen::MatrixXd X = design(4000);
  std::mt19937_64 rng(7), rng2(7);
  const Trial pre = one(X, 0.0, 1.0, rng, 1, Prewhitening::kResidualAr1);
  const Trial plain = one(X, 0.0, 1.0, rng2);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(pre.robust_var[j] / plain.robust_var[j], 1.0, 0.1) << j;
}

TEST(RobustCovariance, IsTheClassicalOneForWhiteNoise) {
  const Eigen::MatrixXd X = design(4000);
  std::mt19937_64 rng(7);
  const Trial t = one(X, 0.0, 1.0, rng);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(t.robust_var[j] / t.white_var[j], 1.0, 0.1) << j;
}

TEST(RobustCovariance, GroupsTheRowsOfOneSample) {
  // Two rows per sample with the same noise (x and y of one frame, fully correlated): grouped, the
  // robust variance counts them as one sample's score; a fixed bandwidth 0 then equals the exact
  // covariance of the grouped scores, sum_f g_f g_f^T between the bread.
  const int N = 2000;
  Eigen::MatrixXd X(2 * N, 1);
  Eigen::VectorXd r(2 * N);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int f = 0; f < N; ++f) {
    X(2 * f, 0) = X(2 * f + 1, 0) = 1.0;
    r[2 * f] = r[2 * f + 1] = g(rng);
  }
  r.array() -= r.mean();
  const double grouped = newey_west_covariance(X, r, 2, 0).covariance(0, 0);
  const double rows = newey_west_covariance(X, r, 1, 0).covariance(0, 0);
  const double expect = 4.0 * r.head(2 * N).squaredNorm() / 2.0 / std::pow(2.0 * N, 2) * N / (N - 1.0);
  EXPECT_NEAR(grouped / expect, 1.0, 1e-9);
  EXPECT_NEAR(grouped / rows, 2.0, 0.01);  // rows taken as independent: half the variance
}

TEST(RobustCovariance, RejectsBadInput) {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Ones(10, 2);  // rank 1
  EXPECT_THROW(newey_west_covariance(X, Eigen::VectorXd::Ones(10), 1), std::invalid_argument);
  EXPECT_THROW(newey_west_covariance(Eigen::MatrixXd::Ones(9, 1), Eigen::VectorXd::Ones(10), 1), std::invalid_argument);
  EXPECT_THROW(newey_west_covariance(Eigen::MatrixXd::Ones(10, 1), Eigen::VectorXd::Ones(10), 3), std::invalid_argument);
}

}  // namespace
}  // namespace flexid::identify
