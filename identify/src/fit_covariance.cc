// Stage 4 of the fit: at the solution, the residuals, the rank of the Jacobian, the covariance scaled
// by the residual variance, the checks that make a fit "converged", and the summary.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>

#include "fit_stages.h"
#include "flexid/identify/fit.h"
#include "flexid/identify/fit_unknowns.h"
#include "flexid/identify/plausibility.h"

namespace flexid::identify::detail {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Rank {
  double reciprocal_condition = 0.0;  // of the column-scaled J^T J
  Eigen::VectorXd weakest;            // the right singular vector of the smallest singular value
};

Rank rank_of(const RowMajor& J) {
  Eigen::MatrixXd Js = J;
  bool zero_column = false;
  for (Eigen::Index j = 0; j < Js.cols(); ++j) {
    const double norm = Js.col(j).norm();
    if (norm > 0) {
      Js.col(j) /= norm;
    } else {
      zero_column = true;
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  Rank r;
  r.reciprocal_condition = zero_column || !(sv[0] > 0) ? 0.0 : std::pow(sv[sv.size() - 1] / sv[0], 2);
  r.weakest = svd.matrixV().col(Js.cols() - 1);
  return r;
}

// The first unknown whose std says the track does not determine it (FitOptions::max_relative_std).
std::string undetermined_unknown(const FitSummary& s, const FitOptions& o) {
  for (const FitParameter& p : s.parameters) {
    const bool relative = p.name == "youngs_modulus_pa" || p.name == "tip_mass_kg";
    if ((relative && !(p.std <= o.max_relative_std * std::abs(p.value))) ||
        (p.name == "alpha_per_s" &&
         !(p.std <= std::max(o.max_relative_std * std::abs(p.value), o.alpha_std_floor_per_s))) ||
        !std::isfinite(p.std))
      return p.name;
  }
  return "";
}

void set_parameters(const Layout& L, const std::vector<double>& x, const std::vector<double>& x_start,
                    const std::vector<double>& x_initial, const Eigen::VectorXd& unit, FitSummary* s) {
  for (FitUnknown u : L.unknowns) {
    const int i = L.at(u);
    FitParameter p;
    p.name = fit_unknown_info(u).name;
    p.start = x_start[i] * unit[i];
    p.initial = x_initial[i] * unit[i];
    p.value = x[i] * unit[i];
    p.std = std::sqrt(s->covariance(i, i));
    s->parameters.push_back(p);
  }
  const int e = L.at(FitUnknown::kYoungsModulus), a = L.at(FitUnknown::kAlpha);
  s->youngs_modulus_pa = x[e] * unit[e];
  s->youngs_modulus_std_pa = std::sqrt(s->covariance(e, e));
  s->alpha_per_s = x[a];
  s->alpha_std_per_s = std::sqrt(s->covariance(a, a));
  s->correlation_e_alpha = s->covariance(e, a) / std::sqrt(s->covariance(e, e) * s->covariance(a, a));
}

// Unknowns that ended on a bound of their box (fit_unknowns.h): there the least squares did not
// find a minimum, and the covariance (of an interior minimum) does not apply.
void warn_at_bounds(const Layout& L, const FitOptions& o, const std::vector<double>& x, FitSummary* s) {
  for (FitUnknown u : L.unknowns) {
    const FitUnknownInfo& info = fit_unknown_info(u);
    const double v = x[L.at(u)], lo = info.lower(o), hi = info.upper(o);
    const double tol = 1e-9 * std::max(1.0, std::abs(v));
    if (!(v <= lo + tol) && !(v >= hi - tol)) continue;
    const FitParameter* p = s->find(info.name);
    s->warnings.push_back({"at_bound", Severity::kUntrusted,
                           std::string(info.name) + " ended on its bound (" + format_number(p->value) + " " +
                               info.unit + "): the track pulls it outside the physical range " +
                               (u == FitUnknown::kAlpha || u == FitUnknown::kBeta ? "(negative damping?)" : "") +
                               "; its std does not apply",
                           info.name});
  }
}

void set_verdict(const ceres::Solver::Summary& cs, bool rank_ok, const Rank& rank, const FitOptions& o,
                 FitSummary* s) {
  const std::string undetermined = rank_ok ? undetermined_unknown(*s, o) : "";
  s->converged = cs.termination_type == ceres::CONVERGENCE && rank_ok && undetermined.empty();
  if (cs.termination_type != ceres::CONVERGENCE)
    s->warnings.push_back({"not_converged", Severity::kUntrusted, "the fit did not converge: " + cs.message, ""});
  if (!rank_ok) {
    // The unknown that dominates the least-determined direction.
    Eigen::Index worst = 0;
    rank.weakest.cwiseAbs().maxCoeff(&worst);
    const std::string& name = s->parameters[static_cast<size_t>(worst)].name;
    s->warnings.push_back({"rank_deficient", Severity::kUntrusted,
                           "the covariance is rank-deficient (reciprocal condition " +
                               format_number(s->reciprocal_condition) + "): " + name +
                               " is not determined by this track (too short, or unknowns that trade off)",
                           name});
  } else if (!undetermined.empty()) {
    const FitParameter* p = s->find(undetermined);
    s->warnings.push_back({"undetermined", Severity::kUntrusted,
                           undetermined + " is not determined by this track (" + format_number(p->value) + " +- " +
                               format_number(p->std) + "): too short, or too little motion",
                           undetermined});
  }
  if (auto w = implausible_modulus(s->youngs_modulus_pa, "the fit")) s->warnings.push_back(*w);
}

}  // namespace

void summarise_solution(FitModel& model, LeastSquares& solver, const FitOptions& o, const std::vector<double>& x,
                        const std::vector<double>& x_start, const std::vector<double>& x_initial,
                        const Eigen::VectorXd& unit, FitSummary* s) {
  const Layout& L = model.layout();
  const int m = model.num_residuals();
  std::vector<double> r(static_cast<size_t>(m));
  RowMajor J(m, L.n);
  try {
    model.evaluate(x.data(), r.data(), J.data());
  } catch (const std::exception& e) {
    throw FitError(std::string("fit: the simulation failed at the solution: ") + e.what());
  }
  double ss = 0;
  for (double v : r) ss += v * v;
  s->residuals = m;
  s->rms_residual_m = std::sqrt(ss / m);
  s->residual_std_m = std::sqrt(ss / std::max(1, m - L.n));
  const Rank rank = rank_of(J);
  s->reciprocal_condition = rank.reciprocal_condition;
  bool rank_ok = s->reciprocal_condition >= o.min_reciprocal_condition;
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(L.n, L.n, std::numeric_limits<double>::quiet_NaN());
  if (rank_ok) {
    Eigen::MatrixXd c;
    rank_ok = solver.unscaled_covariance(&c);
    if (rank_ok) C = c * (s->residual_std_m * s->residual_std_m);
  }
  s->covariance = unit.asDiagonal() * C * unit.asDiagonal();
  set_parameters(L, x, x_start, x_initial, unit, s);
  s->time_shift_s = model.time_shift(x.data());
  s->iterations = solver.summary().num_successful_steps + solver.summary().num_unsuccessful_steps;
  s->termination = termination_text(solver.summary());
  set_verdict(solver.summary(), rank_ok, rank, o, s);
  warn_at_bounds(L, o, x, s);
  warn_implausible_motion(model, r, o, s);
  std::vector<Eigen::Vector3d> world;
  model.fitted(x.data(), &world, &s->predicted);
  s->x_fit_m.resize(world.size());
  s->y_fit_m.resize(world.size());
  for (size_t k = 0; k < world.size(); ++k) {
    s->x_fit_m[k] = world[k].x();
    s->y_fit_m[k] = world[k].y();
  }
  if (s->model == "plate") {
    s->z_fit_m.resize(world.size());
    for (size_t k = 0; k < world.size(); ++k) s->z_fit_m[k] = world[k].z();
  }
  s->dimensions = model.dimensions();
  s->observation = model.observation().name();
}

}  // namespace flexid::identify::detail
