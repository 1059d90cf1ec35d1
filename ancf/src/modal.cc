#include "flexid/ancf/modal.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/ancf/errors.h"
#include "flexid/ancf/plate_model.h"
#include "matrix_ops.h"

namespace flexid::ancf {

template <class Model>
std::vector<Mode> linearized_modes(const Model& model, const Eigen::VectorXd& q, const Parameters<double>& p,
                                   int count) {
  typename Model::Matrix K = model.make_matrix(), M = model.make_matrix();
  model.iteration_matrix(q, 0.0, 0.0, 1.0, p, 1.0, &K);
  model.iteration_matrix(q, 1.0, 0.0, 0.0, p, 1.0, &M);
  Eigen::MatrixXd Kd = matrix_ops::dense(K), Md = matrix_ops::dense(M);
  Kd = 0.5 * (Kd + Kd.transpose()).eval();  // symmetric up to round-off
  Md = 0.5 * (Md + Md.transpose()).eval();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kd, Md);
  if (eig.info() != Eigen::Success)
    throw SimulationError(std::string(Model::kName) + " modal analysis: the eigenproblem failed", 0.0);
  std::vector<Mode> modes;
  const int n = static_cast<int>(eig.eigenvalues().size());
  for (int i = 0; i < n && static_cast<int>(modes.size()) < count; ++i) {
    const double lam = eig.eigenvalues()[i];
    if (!(lam > 0.0))
      throw SimulationError(std::string(Model::kName) + " modal analysis: the equilibrium is not stable (eigenvalue <= 0)",
                            0.0);
    Mode m;
    m.omega_rad_s = std::sqrt(lam);
    m.f_hz = m.omega_rad_s / (2.0 * M_PI);
    m.zeta = p.alpha_per_s / (2.0 * m.omega_rad_s) + p.beta_s * m.omega_rad_s / 2.0;
    m.shape = eig.eigenvectors().col(i);
    modes.push_back(std::move(m));
  }
  return modes;
}

template std::vector<Mode> linearized_modes<CantileverModel>(const CantileverModel&, const Eigen::VectorXd&,
                                                              const Parameters<double>&, int);
template std::vector<Mode> linearized_modes<PlateModel>(const PlateModel&, const Eigen::VectorXd&,
                                                         const Parameters<double>&, int);

}  // namespace flexid::ancf
