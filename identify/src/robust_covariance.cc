#include "flexid/identify/robust_covariance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace flexid::identify {

namespace {

// The scores g_f (one row per sample).
Eigen::MatrixXd scores(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, int d) {
  const Eigen::Index F = r.size() / d, n = J.cols();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(F, n);
  for (Eigen::Index f = 0; f < F; ++f)
    for (int i = 0; i < d; ++i) g.row(f) += r[d * f + i] * J.row(d * f + i);
  return g;
}

// The scores after each residual series' AR(1) part is moved into the Jacobian (the header's
// Prewhitening::kResidualAr1); *rho_max = the largest |rho| removed.
Eigen::MatrixXd prewhitened_scores(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, int d, double* rho_max) {
  const Eigen::Index F = r.size() / d, n = J.cols();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(F, n);
  *rho_max = 0;
  for (int i = 0; i < d; ++i) {
    const Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<>> ri(r.data() + i, F, Eigen::InnerStride<>(d));
    const double den = ri.head(F - 1).squaredNorm();
    const double raw = den > 0 ? ri.head(F - 1).dot(ri.tail(F - 1)) / den : 0.0;
    const double rho = std::clamp(raw + (1 + 3 * raw) / static_cast<double>(F), -0.99, 0.99);  // Kendall's bias
    *rho_max = std::max(*rho_max, std::abs(rho));
    // h_f = K_f e_f; at f = 0 the header's sqrt(1 - rho^2) of K_0 and of e_0 cancel.
    Eigen::RowVectorXd K = J.row(d * (F - 1) + i);
    for (Eigen::Index f = F - 1; f >= 0; --f) {
      if (f < F - 1) K = J.row(d * f + i) + rho * K;
      h.row(f) += (f > 0 ? ri[f] - rho * ri[f - 1] : ri[0]) * K;
    }
  }
  return h;
}

// Andrews' AR(1) plug-in bandwidth for the Bartlett kernel, and the largest AR(1) coefficient.
int andrews_bandwidth(const Eigen::MatrixXd& g, double* ar1) {
  const Eigen::Index F = g.rows();
  double num = 0, den = 0;
  *ar1 = 0;
  for (Eigen::Index j = 0; j < g.cols(); ++j) {
    const Eigen::VectorXd x = g.col(j).array() - g.col(j).mean();
    const double s = x.squaredNorm();
    if (!(s > 0)) continue;
    const Eigen::VectorXd xs = x / std::sqrt(s / F);
    double rho = xs.head(F - 1).dot(xs.tail(F - 1)) / xs.head(F - 1).squaredNorm();
    rho = std::clamp(rho, -0.999, 0.999);
    const double e = (xs.tail(F - 1) - rho * xs.head(F - 1)).squaredNorm() / (F - 1);  // innovation variance
    const double e2 = e * e;
    num += 4 * rho * rho * e2 / (std::pow(1 - rho, 6) * std::pow(1 + rho, 2));
    den += e2 / std::pow(1 - rho, 4);
    *ar1 = std::max(*ar1, rho);
  }
  if (!(den > 0)) return 0;
  const double L = 1.1447 * std::cbrt(num / den * static_cast<double>(F));
  return static_cast<int>(std::min<double>(std::floor(L), static_cast<double>(F - 1)));
}

// The Bartlett-kernel long-run covariance of the rows of e at lag truncation L.
Eigen::MatrixXd bartlett(const Eigen::MatrixXd& e, int L) {
  const Eigen::Index F = e.rows();
  Eigen::MatrixXd S = e.transpose() * e;
  for (int l = 1; l <= L; ++l) {
    const Eigen::MatrixXd G = e.topRows(F - l).transpose() * e.bottomRows(F - l);
    S += (1.0 - static_cast<double>(l) / (L + 1)) * (G + G.transpose());
  }
  return S;
}

}  // namespace

RobustCovariance newey_west_covariance(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, int d, int bandwidth,
                                       Prewhitening prewhitening) {
  if (d < 1 || r.size() == 0 || r.size() % d != 0 || J.rows() != r.size())
    throw std::invalid_argument("newey_west_covariance: J and r do not fit the rows per sample");
  const Eigen::Index n = J.cols(), F = r.size() / d;
  if (F <= n) throw std::invalid_argument("newey_west_covariance: fewer samples than unknowns");
  const Eigen::MatrixXd B = J.transpose() * J;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(B);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0))
    throw std::invalid_argument("newey_west_covariance: J is rank-deficient");
  RobustCovariance out;
  const Eigen::MatrixXd g =
      prewhitening == Prewhitening::kResidualAr1 ? prewhitened_scores(J, r, d, &out.residual_ar1) : scores(J, r, d);
  out.bandwidth = bandwidth >= 0 ? std::min<int>(bandwidth, static_cast<int>(F - 1)) : andrews_bandwidth(g, &out.ar1);
  const Eigen::MatrixXd S = bartlett(g, out.bandwidth);
  const Eigen::MatrixXd Binv = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  out.covariance = static_cast<double>(F) / static_cast<double>(F - n) * Binv * S * Binv;
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose()).eval();
  return out;
}

}  // namespace flexid::identify
