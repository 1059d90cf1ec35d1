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
  double residual_ar1 = 0.0;   ///< the largest residual AR(1) coefficient removed (Prewhitening::kResidualAr1)
};

/// What the kernel is given.
enum class Prewhitening {
  kNone,         ///< the scores g_f themselves (Newey and West, 1987)
  kResidualAr1,  ///< each residual series' AR(1) part moved into the Jacobian first (below)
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
/// larger in variance. The kernel alone is biased low under strong correlation (AR(1) rho = 0.9: ~22 %
/// in variance, rho 0.97: ~35 %). Prewhitening the scores by a VAR(1) (Andrews and Monahan, 1992) is
/// misspecified for a fit, whose scores are the residuals modulated by an oscillating Jacobian (it
/// doubled the standard error of E against the scatter of repeated fits).
///
/// Prewhitening::kResidualAr1 removes most of that bias (to ~5 % at rho 0.9, ~10 % at 0.97) without
/// touching the scores' modulation: for each of
/// the rows_per_sample residual series, rho = its lag-one autocorrelation (clamped to +-0.99) and
///   e_0 = sqrt(1 - rho^2) r_0,  e_f = r_f - rho r_{f-1}           (e = W r),
///   K_{F-1} = J_{F-1},  K_f = J_f + rho K_{f+1},  K_0 = (J_0 + rho K_1) / sqrt(1 - rho^2)   (K = W^-T J),
/// so that J^T r = K^T e exactly; the kernel then takes the scores h_f = sum_i K_i^T e_i, which are
/// uncorrelated when the residuals are AR(1), and corrects what correlation is left. rho carries
/// Kendall's bias correction (1 + 3 rho) / F (a short series' lag-one coefficient is low). With AR(1)
/// residuals of known rho, S tends to J^T Sigma J, the exact middle of the sandwich.
/// Throws std::invalid_argument for inconsistent sizes or a rank-deficient J.
RobustCovariance newey_west_covariance(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, int rows_per_sample,
                                       int bandwidth = -1, Prewhitening prewhitening = Prewhitening::kNone);

}  // namespace flexid::identify
