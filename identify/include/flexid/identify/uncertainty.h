// An uncertainty budget in the manner of the GUM: the components of each estimate's standard
// uncertainty, their sum in quadrature, and each one's share.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexid/identify/tolerances.h"

namespace flexid::identify {

/// One component: how much of each parameter's uncertainty one source explains.
struct UncertaintyComponent {
  std::string name;         ///< "statistical", "discretisation", or an input's name ("length_m", "frame_rate")
  std::string kind;         ///< "A" (from the data's scatter), "B" (an input's tolerance), "model" (the mesh)
  std::string description;  ///< one phrase for a person
  Eigen::VectorXd std;      ///< per parameter, in its unit: the signed contribution (sensitivity x input std;
                            ///< for "statistical" the robust standard error, >= 0)
  // Type B only: the input and its tolerance.
  double input_value = 0.0, input_std = 0.0;
  std::string input_unit;
  bool defaulted = false;   ///< the tolerance is the documented default, not the user's
  std::string rule;         ///< how that default was made
};

/// A type B component: input t's contribution `std` (per parameter) with t's value, tolerance, unit
/// and default.
UncertaintyComponent input_component(const InputTolerance& t, const Eigen::VectorXd& std,
                                     const std::string& description);

struct UncertaintyBudget {
  std::vector<std::string> parameters;          ///< the estimates' names (FIT.json keys)
  std::vector<UncertaintyComponent> components;
  /// The classical standard errors (white, independent residuals), for comparison; not in the total.
  Eigen::VectorXd white_noise_std;
  /// The statistical part's covariance (robust), to which each other component adds c c^T.
  Eigen::MatrixXd statistical_covariance;
  int bandwidth = 0;  ///< of the robust covariance [samples]
  /// What the budget leaves out (for example a camera's intrinsics), shown beside it.
  std::vector<std::string> not_included;

  bool empty() const { return components.empty(); }
  int index(const std::string& parameter) const;  ///< -1 when absent
  /// The total standard uncertainty of each parameter: the root-sum-square of the components.
  Eigen::VectorXd total() const;
  /// The total covariance: the statistical one plus c c^T of every other (independent) component.
  Eigen::MatrixXd covariance() const;
  /// The share of the total variance of parameter p that component c explains, in [0, 1], given
  /// total() (computed once by callers that ask for many shares).
  double share(size_t c, int p, const Eigen::VectorXd& total) const;
  const UncertaintyComponent* find(const std::string& component) const;
};

}  // namespace flexid::identify
