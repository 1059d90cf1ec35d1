#include "flexid/identify/modulus_estimates.h"

#include "flexid/identify/ancf_modulus.h"

namespace flexid::identify {

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::AnyExperiment& experiment, double f1,
                                                      double f1_std, const SpecTolerances& tolerances) {
  if (const auto* beam = std::get_if<ancf::BeamExperiment>(&experiment))
    return youngs_modulus_estimates(beam->structure, f1, f1_std, tolerances);
  const auto& plate = std::get<ancf::PlateExperiment>(experiment);
  return ancf_modulus_estimates<ancf::PlateModel>(plate.structure, f1, f1_std, plate.simulation.statics, true);
}

}  // namespace flexid::identify
