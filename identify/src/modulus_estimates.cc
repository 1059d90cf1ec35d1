#include "flexid/identify/modulus_estimates.h"

#include "flexid/identify/ancf_modulus.h"

namespace flexid::identify {

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::AnyExperiment& experiment, double f1,
                                                      double f1_std, const SpecTolerances& tolerances) {
  return youngs_modulus_estimates(experiment, f1, frequency_budget(f1_std), tolerances);
}

std::vector<ModulusEstimate> youngs_modulus_estimates(const ancf::AnyExperiment& experiment, double f1,
                                                      const UncertaintyBudget& f1_budget, const SpecTolerances& tolerances) {
  if (const auto* beam = std::get_if<ancf::BeamExperiment>(&experiment))
    return youngs_modulus_estimates(beam->structure, f1, f1_budget, tolerances);
  const auto& plate = std::get<ancf::PlateExperiment>(experiment);
  const int i = f1_budget.index("f_hz");
  const double f1_std = i >= 0 ? f1_budget.total()[i] : 0.0;
  std::vector<ModulusEstimate> out =
      ancf_modulus_estimates<ancf::PlateModel>(plate.structure, f1, f1_std, plate.simulation.statics, true);
  // dE/df from the estimate's frequency part: each of f1's components carried through it.
  for (ModulusEstimate& e : out) {
    e.budget.parameters = {"youngs_modulus_pa"};
    const double dE_df = f1_std > 0 ? e.std_from_frequency_pa / f1_std : 0.0;
    for (const UncertaintyComponent& fc : f1_budget.components) {
      UncertaintyComponent c = fc;
      c.std = Eigen::VectorXd::Constant(1, dE_df * fc.std[i]);
      e.budget.components.push_back(c);
    }
    if (i >= 0 && f1_budget.white_noise_std.size() > i)
      e.budget.white_noise_std = Eigen::VectorXd::Constant(1, dE_df * f1_budget.white_noise_std[i]);
    e.budget.not_included = {"the plate's inputs (length, width, thickness, density, tip body)",
                             "the amplitude's shift of f1 (the plate's model is not released here)"};
  }
  return out;
}

}  // namespace flexid::identify
