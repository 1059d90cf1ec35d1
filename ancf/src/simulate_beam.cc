// The simulation of a beam experiment: simulate.h and impact.h instantiated for CantileverModel and every scalar.
#include "flexid/ancf/cantilever_model.h"
#include "scalar_instantiation.h"
#include "simulate_impl.h"

namespace flexid::ancf {

template Eigen::VectorXd impact_velocity<CantileverModel>(const CantileverModel&, const Eigen::VectorXd&, const Parameters<double>&,
                                               const Eigen::Matrix<double, CantileverModel::kDim, 1>&, double);
template MarkerPath<double, CantileverModel::kDim> simulate_marker<CantileverModel>(const Experiment<CantileverModel>&, IntegratorSummary*);
#define FLEXID_INSTANTIATE(T) FLEXID_ANCF_INSTANTIATE_SIMULATION(CantileverModel, T)
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
