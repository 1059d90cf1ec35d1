#include "flexid/ancf/experiment.h"

namespace flexid::ancf {

MarkerPath<double> simulate_marker(const CantileverExperiment& experiment, IntegratorSummary* summary) {
  const CantileverModel model(experiment.beam);
  return simulate_marker<double>(model, experiment, model.nominal_parameters(), summary);
}

}  // namespace flexid::ancf
