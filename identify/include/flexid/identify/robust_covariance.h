// The covariance of least-squares estimates when the residuals are autocorrelated: the sandwich
// (B^-1 S B^-1) with the Newey-West estimate of the scores' long-run covariance S.
#pragma once

#include <Eigen/Core>

namespace flexid::identify {

/// The estimates' covariance and how it was made.
struct RobustCovariance {
  Eigen::MatrixXd covariance;  ///< of the unknowns, in J's column units
  int bandwidth = 0;           ///< the Bartlett kernel's lag truncation L [samples]
  double ar1 = 0.0;            ///< the largest first-order autocorrelation of the scores
};

/// For residuals r (rows_per_sample rows per sample, samples in time order) and their Jacobian J
/// (r.size() x n, of full column rank), the heteroscedasticity- and autocorrelation-consistent
/// covariance of the least-squares estimates:
///   C = F/(F-n) B^-1 S B^-1,  B = J^T J,  S = G_0 + sum_{l=1..L} (1 - l/(L+1)) (G_l + G_l^T),
///   G_l = sum_f g_f g_{f+l}^T,  g_f = sum over sample f's rows of J_i^T r_i   (F samples),
/// the Bartlett kernel keeping S positive semi-definite (Newey and West, 1987). bandwidth < 0 chooses
/// L from the data by Andrews' (1991) AR(1) plug-in for the Bartlett kernel,
///   L = 1.1447 (a F)^(1/3),  a = sum_j 4 rho_j^2 s_j^4 / ((1-rho_j)^6 (1+rho_j)^2) / sum_j s_j^4/(1-rho_j)^4,
/// over the score components j (each scaled to unit variance), capped at F - 1. With white residuals
/// it tends to the classical s^2 B^-1; with residuals correlated over k samples it is about k times
/// larger in variance. No prewhitening: a fit's scores are the residuals modulated by the oscillating
/// Jacobian, for which a VAR(1) recolouring (Andrews and Monahan, 1992) is misspecified (it doubled
/// the standard error of E against the scatter of repeated fits); the kernel's own downward bias
/// under strong correlation (AR(1) rho = 0.9: ~22 % in variance) is the price. Throws std::invalid_argument for inconsistent sizes or a rank-deficient J.
RobustCovariance newey_west_covariance(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, int rows_per_sample,
                                       int bandwidth = -1);

}  // namespace flexid::identify
