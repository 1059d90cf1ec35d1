// The simulation of a plate experiment: simulate.h and impact.h instantiated for PlateModel and every scalar.
#include "flexid/ancf/plate_model.h"
#include "scalar_instantiation.h"
#include "simulate_impl.h"

namespace flexid::ancf {

template Eigen::VectorXd impact_velocity<PlateModel>(const PlateModel&, const Eigen::VectorXd&, const Parameters<double>&,
                                               const Eigen::Matrix<double, PlateModel::kDim, 1>&, double);
template MarkerPath<double, PlateModel::kDim> simulate_marker<PlateModel>(const Experiment<PlateModel>&, IntegratorSummary*);
#define FLEXID_INSTANTIATE(T) FLEXID_ANCF_INSTANTIATE_SIMULATION(PlateModel, T)
FLEXID_ANCF_FOR_EACH_SCALAR(FLEXID_INSTANTIATE)
#undef FLEXID_INSTANTIATE

}  // namespace flexid::ancf
