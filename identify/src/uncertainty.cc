#include "flexid/identify/uncertainty.h"

#include <cmath>

namespace flexid::identify {

UncertaintyComponent input_component(const InputTolerance& t, const Eigen::VectorXd& std,
                                     const std::string& description) {
  UncertaintyComponent c;
  c.name = t.name;
  c.kind = "B";
  c.description = description;
  c.std = std;
  c.input_value = t.value;
  c.input_std = t.std;
  c.input_unit = t.unit;
  c.defaulted = t.defaulted;
  c.rule = t.rule;
  return c;
}

int UncertaintyBudget::index(const std::string& parameter) const {
  for (size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i] == parameter) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd UncertaintyBudget::total() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(parameters.size()));
  for (const UncertaintyComponent& c : components) v += c.std.cwiseAbs2();
  return v.cwiseSqrt();
}

Eigen::MatrixXd UncertaintyBudget::covariance() const {
  const Eigen::Index n = static_cast<Eigen::Index>(parameters.size());
  Eigen::MatrixXd C = statistical_covariance.size() == n * n ? statistical_covariance : Eigen::MatrixXd::Zero(n, n);
  for (const UncertaintyComponent& c : components)
    if (c.name != "statistical") C += c.std * c.std.transpose();
  return C;
}

double UncertaintyBudget::share(size_t c, int p, const Eigen::VectorXd& total) const {
  const double t = total[p];
  return t > 0 ? std::pow(components[c].std[p] / t, 2) : 0.0;
}

const UncertaintyComponent* UncertaintyBudget::find(const std::string& name) const {
  for (const UncertaintyComponent& c : components)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace flexid::identify
