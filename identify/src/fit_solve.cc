// Stage 3 of the fit: the least squares (Ceres), and the covariance of its solution.
#include <cmath>

#include "fit_stages.h"
#include "flexid/identify/fit.h"

namespace flexid::identify::detail {

namespace {

class SimulationCost : public ceres::CostFunction {
 public:
  explicit SimulationCost(FitModel* model) : model_(model) {
    set_num_residuals(model->num_residuals());
    mutable_parameter_block_sizes()->push_back(model->layout().n);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return model_->try_evaluate(parameters[0], residuals, jacobians ? jacobians[0] : nullptr);
  }

 private:
  FitModel* model_;
};

ceres::Problem::Options problem_options() {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  return po;
}

std::string termination_name(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE: return "CONVERGENCE";
    case ceres::NO_CONVERGENCE: return "NO_CONVERGENCE";
    case ceres::FAILURE: return "FAILURE";
    case ceres::USER_SUCCESS: return "USER_SUCCESS";
    case ceres::USER_FAILURE: return "USER_FAILURE";
  }
  return "UNKNOWN";
}

}  // namespace

LeastSquares::LeastSquares(FitModel& model, const FitOptions& o, std::vector<double>* x)
    : model_(model), options_(o), x_(*x), problem_(problem_options()) {
  ceres::LossFunction* loss = nullptr;
  if (o.loss == FitOptions::Loss::kHuber) loss = new ceres::HuberLoss(o.loss_scale_m);
  if (o.loss == FitOptions::Loss::kCauchy) loss = new ceres::CauchyLoss(o.loss_scale_m);
  problem_.AddResidualBlock(new SimulationCost(&model_), loss, x_.data());
  const Layout& L = model_.layout();
  for (FitUnknown u : L.unknowns) {
    const FitUnknownInfo& info = fit_unknown_info(u);
    const double lo = info.lower(o), hi = info.upper(o);
    if (std::isfinite(lo)) problem_.SetParameterLowerBound(x_.data(), L.at(u), lo);
    if (std::isfinite(hi)) problem_.SetParameterUpperBound(x_.data(), L.at(u), hi);
  }
}

void LeastSquares::solve() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.gradient_tolerance = options_.gradient_tolerance;
  so.parameter_tolerance = options_.parameter_tolerance;
  so.minimizer_progress_to_stdout = options_.verbose;
  so.logging_type = options_.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.num_threads = 1;
  ceres::Solve(so, &problem_, &ceres_summary_);
  const ceres::TerminationType t = ceres_summary_.termination_type;
  if (t == ceres::FAILURE || t == ceres::USER_FAILURE)
    throw FitError("fit: the least squares failed (" + ceres_summary_.message + ")" +
                   (model_.first_failure.empty() ? "" : "; the simulation failed: " + model_.first_failure));
}

std::string termination_text(const ceres::Solver::Summary& s) {
  return termination_name(s.termination_type) + ": " + s.message;
}

bool LeastSquares::unscaled_covariance(Eigen::MatrixXd* c) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-14;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {{x_.data(), x_.data()}};
  if (!cov.Compute(blocks, &problem_)) return false;
  const int n = model_.layout().n;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> cr(n, n);
  cov.GetCovarianceBlock(x_.data(), x_.data(), cr.data());
  *c = cr;
  return true;
}

}  // namespace flexid::identify::detail
