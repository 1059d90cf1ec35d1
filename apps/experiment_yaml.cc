#include "experiment_yaml.h"

#include <cstdio>

#include "experiment_sections.h"
#include "input_error.h"
#include "resource_limits.h"

namespace flexid::app {

void read_simulation_section(const YamlSection& top, ancf::SimulationSettings* settings) {
  auto sim = top.optional_section("simulation", {"duration_s", "step_s", "spectral_radius"});
  if (!sim) return;
  settings->duration_s = sim->positive_or("duration_s", 10.0);
  settings->integrator.step_s = sim->positive_or("step_s", 1.0e-3);
  settings->integrator.spectral_radius =
      sim->has("spectral_radius") ? sim->number_in("spectral_radius", 0.0, 1.0) : 0.9;
  if (!(settings->integrator.step_s <= settings->duration_s))
    sim->fail("step_s", "'simulation.step_s' must be at most 'simulation.duration_s' (default 10 s)");
  const double steps = settings->duration_s / settings->integrator.step_s;
  char what[160];
  std::snprintf(what, sizeof what, "'simulation.duration_s' / 'simulation.step_s' = %.3g steps: the simulation", steps);
  require_memory(sim->file(), sim->line_of(sim->has("duration_s") ? "duration_s" : "step_s"), steps * kBytesPerSimulatedStep, what);
}

void read_damping_section(const YamlSection& top, ancf::RayleighDamping* damping) {
  if (auto d = top.optional_section("damping", {"alpha_per_s", "beta_s"})) {
    damping->alpha_per_s = d->non_negative_or("alpha_per_s", 0.0);
    damping->beta_s = d->non_negative_or("beta_s", 0.0);
  }
}

template <int D>
ancf::InitialCondition<D> read_initial_section(const YamlSection& top) {
  ancf::InitialCondition<D> ic;
  auto in = top.optional_section("initial", {"shape", "tip_force_n", "tip_velocity_m_s"});
  if (!in) return ic;
  const std::string s = in->text("shape");
  if (s == "straight" || (D == 3 && s == "flat")) {
    ic.shape = ancf::InitialShape::kStraight;
  } else if (s == "static_tip_force") {
    ic.shape = ancf::InitialShape::kStaticTipForce;
    ic.tip_force_n = in->numbers("tip_force_n", D);
  } else if (s == "tip_velocity") {
    ic.shape = ancf::InitialShape::kTipVelocity;
    ic.tip_velocity_m_s = in->numbers("tip_velocity_m_s", D);
  } else {
    in->fail("shape", std::string("'initial.shape' must be straight") + (D == 3 ? " (or flat)" : "") +
                          ", static_tip_force or tip_velocity, not '" + s + "'");
  }
  return ic;
}
template ancf::InitialCondition<2> read_initial_section<2>(const YamlSection&);
template ancf::InitialCondition<3> read_initial_section<3>(const YamlSection&);

namespace {

template <class Model>
ancf::Experiment<Model> read_common(const YamlSection& top, typename Model::Spec spec) {
  ancf::Experiment<Model> ex;
  ex.structure = std::move(spec);
  read_damping_section(top, &ex.structure.damping);
  ex.initial = read_initial_section<Model::kDim>(top);
  read_simulation_section(top, &ex.simulation);
  try {
    ex.structure.validate();
  } catch (const std::exception& e) {
    throw InputError(top.file(), e.what());
  }
  return ex;
}

}  // namespace

ExperimentFile read_experiment_file(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  const bool plate = root.IsMap() && root["plate"];
  const YamlSection top(path, root, "", plate ? kPlateTopKeys : kBeamTopKeys);
  ExperimentFile f;
  f.path = path;
  f.description = top.text_or("description", "");
  if (plate) {
    f.experiment = read_common<ancf::PlateModel>(top, read_plate_spec(top, &f.tolerances));
  } else {
    f.experiment = read_common<ancf::CantileverModel>(top, read_beam_spec(top, &f.tolerances));
  }
  read_measurement_section(top, &f.tolerances);
  read_fit_section(top, &f.fit);
  f.fit.uncertainty.tolerances = f.tolerances;
  return f;
}

}  // namespace flexid::app
