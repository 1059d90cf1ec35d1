// Stage 3 of the fit: the least squares (Ceres), and the covariance of its solution.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/Cholesky>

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

// The Gauss-Newton step left at x, (J^T J)^-1 J^T r, and the statistical variances s^2 (J^T J)^-1
// (s^2 the residuals' mean square) from the model's residuals and Jacobian there (cached when the
// point was just evaluated with derivatives). False when they cannot be had.
bool gauss_newton_step_left(FitModel& model, const std::vector<double>& x, Eigen::VectorXd* left,
                            Eigen::VectorXd* var) {
  const int m = model.num_residuals(), n = model.layout().n;
  if (m <= n) return false;
  std::vector<double> r(m), J(static_cast<size_t>(m) * n);
  if (!model.try_evaluate(x.data(), r.data(), J.data())) return false;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(J.data(), m, n);
  const Eigen::Map<const Eigen::VectorXd> rv(r.data(), m);
  const Eigen::LDLT<Eigen::MatrixXd> jtj(Jm.transpose() * Jm);
  if (jtj.info() != Eigen::Success || !jtj.isPositive()) return false;
  *left = jtj.solve(Jm.transpose() * rv);
  *var = rv.squaredNorm() / (m - n) * jtj.solve(Eigen::MatrixXd::Identity(n, n)).diagonal();
  return true;
}

// Ceres's iteration callback for FitOptions::step_tolerance_of_std. After a successful step, at the
// new point: converged when that step moved every unknown by less than the fraction of its
// statistical std, and the Gauss-Newton step left is below one std (a step cut short by the trust
// region far from the optimum does not stop the fit).
class StepBelowStd : public ceres::IterationCallback {
 public:
  StepBelowStd(FitModel& model, const std::vector<double>& x, double fraction)
      : model_(model), x_(x), previous_(x), fraction_(fraction) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    const bool stop = it.iteration > 0 && it.step_is_successful && optimum_is_near();
    if (it.iteration == 0 || it.step_is_successful) previous_ = x_;
    if (!stop) return ceres::SOLVER_CONTINUE;
    converged = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  bool converged = false;

 private:
  bool optimum_is_near() {
    Eigen::VectorXd left, var;
    if (!gauss_newton_step_left(model_, x_, &left, &var)) return false;
    for (Eigen::Index i = 0; i < left.size(); ++i) {
      const double sd = std::sqrt(var[i]);
      if (!(sd > 0.0) || !(std::abs(x_[i] - previous_[i]) < fraction_ * sd) || !(std::abs(left[i]) < sd)) return false;
    }
    return true;
  }
  FitModel& model_;
  const std::vector<double>& x_;
  std::vector<double> previous_;
  double fraction_;
};

// Ceres's iteration callback for LeastSquares::solve_until_step_below: at the start point and after
// every successful step, converged when the Gauss-Newton step left is below the tolerance (an
// unknown on a bound that the step would leave it through counts as there: it cannot move).
class StepLeftBelow : public ceres::IterationCallback {
 public:
  StepLeftBelow(FitModel& model, const std::vector<double>& x, const Eigen::VectorXd& tolerance,
                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper)
      : model_(model), x_(x), tolerance_(tolerance), lower_(lower), upper_(upper) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration > 0 && !it.step_is_successful) return ceres::SOLVER_CONTINUE;
    Eigen::VectorXd left, var;
    if (!gauss_newton_step_left(model_, x_, &left, &var)) return ceres::SOLVER_CONTINUE;
    for (Eigen::Index i = 0; i < left.size(); ++i)
      if ((x_[i] <= lower_[i] && left[i] > 0) || (x_[i] >= upper_[i] && left[i] < 0)) left[i] = 0.0;
    if (!(left.cwiseAbs().array() < tolerance_.array()).all()) return ceres::SOLVER_CONTINUE;
    converged = true;
    last_left = left;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  bool converged = false;
  Eigen::VectorXd last_left;

 private:
  FitModel& model_;
  const std::vector<double>& x_;
  Eigen::VectorXd tolerance_, lower_, upper_;
};

}  // namespace

LeastSquares::LeastSquares(FitModel& model, const FitOptions& o, std::vector<double>* x)
    : model_(model), options_(o), x_(*x), problem_(problem_options()) {
  ceres::LossFunction* loss = nullptr;
  if (o.loss == FitOptions::Loss::kHuber) loss = new ceres::HuberLoss(o.loss_scale_m);
  if (o.loss == FitOptions::Loss::kCauchy) loss = new ceres::CauchyLoss(o.loss_scale_m);
  problem_.AddResidualBlock(new SimulationCost(&model_), loss, x_.data());
  Eigen::VectorXd lower, upper;
  unknown_bounds(model_.layout(), o, &lower, &upper);
  for (int i = 0; i < model_.layout().n; ++i) {
    if (std::isfinite(lower[i])) problem_.SetParameterLowerBound(x_.data(), i, lower[i]);
    if (std::isfinite(upper[i])) problem_.SetParameterUpperBound(x_.data(), i, upper[i]);
  }
}

namespace {

ceres::Solver::Options solver_options(const FitOptions& o) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = o.gradient_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  so.minimizer_progress_to_stdout = o.verbose;
  so.logging_type = o.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.num_threads = 1;
  so.update_state_every_iteration = true;  // the callbacks read x
  return so;
}

}  // namespace

void LeastSquares::solve() {
  ceres::Solver::Options so = solver_options(options_);
  StepBelowStd step_below_std(model_, x_, options_.step_tolerance_of_std);
  if (options_.step_tolerance_of_std > 0.0) so.callbacks.push_back(&step_below_std);
  ceres::Solve(so, &problem_, &ceres_summary_);
  if (step_below_std.converged && ceres_summary_.termination_type == ceres::USER_SUCCESS) {
    ceres_summary_.termination_type = ceres::CONVERGENCE;
    std::ostringstream m;
    m << "Step tolerance reached: the last step moved every unknown by less than " << options_.step_tolerance_of_std
      << " of its statistical standard deviation, the Gauss-Newton step left by less than one.";
    ceres_summary_.message = m.str();
  }
  throw_on_failure();
}

bool LeastSquares::solve_until_step_below(const Eigen::VectorXd& tolerance, int max_iterations) {
  ceres::Solver::Options so = solver_options(options_);
  so.max_num_iterations = max_iterations;
  Eigen::VectorXd lower, upper;
  unknown_bounds(model_.layout(), options_, &lower, &upper);
  StepLeftBelow step_left(model_, x_, tolerance, lower, upper);
  so.callbacks.push_back(&step_left);
  ceres::Solve(so, &problem_, &ceres_summary_);
  throw_on_failure();
  // Ceres's own tolerances may end it first: converged too, without a step left to take.
  if (!step_left.converged) return ceres_summary_.termination_type == ceres::CONVERGENCE;
  // The step left is known: taking it costs nothing (a Gauss-Newton step, within the bounds).
  for (Eigen::Index i = 0; i < lower.size(); ++i)
    x_[i] = std::clamp(x_[i] - step_left.last_left[i], lower[i], upper[i]);
  return true;
}

void LeastSquares::throw_on_failure() const {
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
