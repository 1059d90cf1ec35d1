// How long an experiment is simulated and with which solver settings.
#pragma once

#include "flexid/ancf/integrator_options.h"
#include "flexid/ancf/statics.h"

namespace flexid::ancf {

struct SimulationSettings {
  double duration_s = 10.0;      ///< simulated time from the release [s]
  IntegratorOptions integrator;  ///< integrator.step_s [s] is also the output step
  StaticOptions statics;         ///< for initial shapes that are equilibria
};

}  // namespace flexid::ancf
