#include "flexid/ancf/experiment.h"

#include <Eigen/LU>

#include "flexid/ancf/errors.h"

namespace flexid::ancf {

Eigen::VectorXd impact_velocity(const CantileverModel& model, const Eigen::VectorXd& q, const Parameters<double>& p,
                                const Eigen::Vector2d& tip_velocity_m_s, double step_s) {
  const int n = model.num_dofs();
  BandedMatrix S = model.make_matrix();
  model.iteration_matrix(q, 1.0, 0.0, step_s * step_s, p, 1.0, &S);  // M + h^2 K_t
  BandedLU lu;
  if (!lu.factorize(S)) throw SimulationError("impact velocity: singular M + h^2 K", 0.0);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, 2);
  X(n - 4, 0) = 1.0;
  X(n - 3, 1) = 1.0;
  lu.solve_in_place(X);
  // Once more through M (M + h^2 K)^{-1}: the weights become 1 / (1 + (omega h)^2)^2.
  Eigen::MatrixXd MX(n, 2);
  const BandedMatrix M = model.mass_matrix(q, p.tip_mass_factor);
  for (int c = 0; c < 2; ++c) {
    Eigen::VectorXd x = X.col(c), y;
    M.multiply(x, y);
    MX.col(c) = y;
  }
  lu.solve_in_place(MX);
  X = MX;
  const Eigen::Matrix2d G = X.bottomRows(4).topRows(2);  // end node velocity per unit impulse
  return X * G.partialPivLu().solve(tip_velocity_m_s);
}

MarkerPath<double> simulate_marker(const CantileverExperiment& experiment, IntegratorSummary* summary) {
  const CantileverModel model(experiment.beam);
  return simulate_marker<double>(model, experiment, model.nominal_parameters(), summary);
}

}  // namespace flexid::ancf
