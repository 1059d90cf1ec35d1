// flexid simulate EXP.yaml [-o SIM.csv]: the marker path of the simulated experiment (beam or plate).
#include "verb_simulate.h"

#include <cstdio>
#include <iostream>
#include <memory>

#include "atomic_file.h"
#include "experiment_yaml.h"
#include "flexid/ancf/errors.h"
#include "flexid/ancf/simulate.h"
#include "input_error.h"
#include "verbs.h"

namespace flexid::app {

namespace {

/// SIM.csv: t_s and the marker's D world coordinates, then its D velocity components.
template <int D>
void write_path(std::ostream& out, const ancf::MarkerPath<double, D>& path) {
  static const char* kPos[] = {"x_m", "y_m", "z_m"};
  static const char* kVel[] = {"vx_m_s", "vy_m_s", "vz_m_s"};
  out << "t_s";
  for (int c = 0; c < D; ++c) out << "," << kPos[c];
  for (int c = 0; c < D; ++c) out << "," << kVel[c];
  out << "\n";
  char cell[40];
  std::string line;
  for (size_t i = 0; i < path.size(); ++i) {
    std::snprintf(cell, sizeof cell, "%.6f", path.t_s[i]);
    line = cell;
    for (int c = 0; c < D; ++c) {
      std::snprintf(cell, sizeof cell, ",%.9e", path.position_m[i][c]);
      line += cell;
    }
    for (int c = 0; c < D; ++c) {
      std::snprintf(cell, sizeof cell, ",%.6e", path.velocity_m_s[i][c]);
      line += cell;
    }
    out << line << "\n";
  }
}

}  // namespace

void run_simulate(const SimulateArgs& a) {
  const ExperimentFile f = read_experiment_file(a.experiment);
  ancf::IntegratorSummary summary;
  std::visit(
      [&](const auto& ex) {
        auto path = [&] {
          try {
            return ancf::simulate_marker(ex, &summary);
          } catch (const ancf::SimulationError& e) {
            throw InputError(a.experiment, e.what());
          }
        }();
        if (a.output.empty()) {
          write_path(std::cout, path);
        } else {
          AtomicFile out(a.output);
          write_path(out.stream(), path);
          out.commit();
        }
      },
      f.experiment);
  std::cerr << "flexid simulate: " << f.structure() << ", " << summary.brief_report()
            << (a.output.empty() ? "" : "; wrote " + a.output) << std::endl;
}

Verb add_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate the experiment (ANCF, beam or plate) and write the marker path");
  cmd->add_option("experiment", args->experiment, "experiment.yaml (beam: or plate:)")->required();
  cmd->add_option("-o,--output", args->output,
                  "SIM.csv (t_s,x_m,y_m,vx_m_s,vy_m_s; a plate: t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s); default: stdout");
  return {cmd, [args] { run_simulate(*args); }};
}

}  // namespace flexid::app
