// flexid simulate: the marker path of a simulated experiment.
#pragma once

#include <string>

namespace flexid::app {

struct SimulateArgs {
  std::string experiment;  ///< experiment.yaml
  std::string output;      ///< SIM.csv; empty: stdout
};

void run_simulate(const SimulateArgs& args);

}  // namespace flexid::app
