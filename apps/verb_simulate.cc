// flexid simulate EXP.yaml [-o SIM.csv]: the marker path of the simulated experiment.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "atomic_file.h"
#include "experiment_yaml.h"
#include "flexid/ancf/errors.h"
#include "input_error.h"
#include "verb_simulate.h"
#include "plate_yaml.h"
#include "verbs.h"

namespace flexid::app {

namespace {
void write_path(std::ostream& out, const ancf::MarkerPath<double>& path) {
  out << "t_s,x_m,y_m,vx_m_s,vy_m_s\n";
  char line[160];
  for (size_t i = 0; i < path.t_s.size(); ++i) {
    std::snprintf(line, sizeof line, "%.6f,%.9e,%.9e,%.6e,%.6e\n", path.t_s[i], path.position_m[i].x(),
                  path.position_m[i].y(), path.velocity_m_s[i].x(), path.velocity_m_s[i].y());
    out << line;
  }
}

}  // namespace

void run_simulate(const SimulateArgs& a) {
  if (is_plate_experiment(a.experiment)) return simulate_plate_experiment(a.experiment, a.output);
  const ancf::CantileverExperiment ex = read_experiment(a.experiment);
  ancf::IntegratorSummary summary;
  ancf::MarkerPath<double> path;
  try {
    path = ancf::simulate_marker(ex, &summary);
  } catch (const ancf::SimulationError& e) {
    throw InputError(a.experiment, e.what());
  }
  if (a.output.empty()) {
    write_path(std::cout, path);
  } else {
    AtomicFile f(a.output);
    write_path(f.stream(), path);
    f.commit();
  }
  std::cerr << "flexid simulate: " << summary.brief_report() << (a.output.empty() ? "" : "; wrote " + a.output)
            << std::endl;
}

Verb add_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate the experiment (ANCF) and write the marker path");
  cmd->add_option("experiment", args->experiment, "experiment.yaml")->required();
  cmd->add_option("-o,--output", args->output, "SIM.csv (t_s,x_m,y_m,vx_m_s,vy_m_s); default: stdout");
  return {cmd, [args] { run_simulate(*args); }};
}

}  // namespace flexid::app
