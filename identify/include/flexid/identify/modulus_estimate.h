// One estimate of Young's modulus, with its method and standard uncertainty.
#pragma once

#include <string>

#include "flexid/identify/uncertainty.h"

namespace flexid::identify {

struct ModulusEstimate {
  std::string method;                  ///< "eq2_bare_cantilever", "frequency_equation_tip_body", "ancf_gravity_equilibrium"
  std::string description;
  double youngs_modulus_pa = 0.0;
  double std_pa = 0.0;                 ///< the total of `budget` (the two below and the model components)
  double std_from_frequency_pa = 0.0;  ///< from f1's components (statistical, frame rate, amplitude)
  double std_from_geometry_pa = 0.0;   ///< from the tolerances, by central differences of the method
  double log_slope = 0.0;              ///< d ln f1 / d ln E of the method at the estimate (0.5 for the
                                       ///< formulas and the no-gravity ANCF one; 0: not known)
  UncertaintyBudget budget;            ///< parameter "youngs_modulus_pa": every component (uncertainty.h)
};

}  // namespace flexid::identify
