#include "flexid/ancf/plate_experiment.h"

namespace flexid::ancf {

PlateMarkerPath<double> simulate_plate_marker(const PlateExperiment& experiment, IntegratorSummary* summary) {
  const PlateModel model(experiment.plate);
  return simulate_plate_marker<double>(model, experiment, model.nominal_parameters(), summary);
}

}  // namespace flexid::ancf
