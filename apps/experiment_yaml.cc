#include "experiment_yaml.h"

#include <cmath>

#include "input_error.h"
#include "yaml_section.h"

namespace flexid::app {

void read_simulation_section(const YamlSection& top, ancf::SimulationSettings* settings) {
  auto sim = top.optional_section("simulation", {"duration_s", "step_s", "spectral_radius"});
  if (!sim) return;
  settings->duration_s = sim->number_or("duration_s", 10.0);
  settings->integrator.step_s = sim->number_or("step_s", 1.0e-3);
  settings->integrator.spectral_radius = sim->number_or("spectral_radius", 0.9);
  if (!(settings->duration_s > 0.0)) sim->fail("duration_s", "'simulation.duration_s' must be positive");
  if (!(settings->integrator.step_s > 0.0 && settings->integrator.step_s <= settings->duration_s))
    sim->fail("step_s", "'simulation.step_s' must be positive and at most the duration");
  if (!(settings->integrator.spectral_radius >= 0.0 && settings->integrator.spectral_radius <= 1.0))
    sim->fail("spectral_radius", "'simulation.spectral_radius' must be in [0, 1]");
}

void read_damping_section(const YamlSection& top, ancf::RayleighDamping* damping) {
  if (auto d = top.optional_section("damping", {"alpha_per_s", "beta_s"})) {
    damping->alpha_per_s = d->number_or("alpha_per_s", 0.0);
    damping->beta_s = d->number_or("beta_s", 0.0);
  }
}

ancf::CantileverExperiment read_experiment(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  const YamlSection top(file, root, "",
                        {"beam", "plate", "tip_body", "marker_offset_m", "gravity_m_s2", "damping", "initial",
                         "simulation", "description", "fit"});
  if (top.has("plate")) top.fail("plate", "plate experiments are not supported by this build yet");
  ancf::CantileverExperiment ex;
  ancf::CantileverSpec& b = ex.beam;

  const YamlSection beam = top.section("beam", {"length_m", "cross_section", "density_kg_m3", "youngs_modulus_pa",
                                                "elements", "clamp_angle_deg",
                                                "length_tolerance_m", "density_tolerance_kg_m3"});
  b.length_m = beam.number("length_m");
  const YamlSection cs = beam.section("cross_section", {"shape", "diameter_m", "width_m", "thickness_m",
                                                        "diameter_tolerance_m", "width_tolerance_m",
                                                        "thickness_tolerance_m"});
  const std::string shape = cs.text("shape");
  if (shape == "circle") {
    b.section = ancf::CrossSection::circle(cs.number("diameter_m"));
  } else if (shape == "rectangle") {
    b.section = ancf::CrossSection::rectangle(cs.number("width_m"), cs.number("thickness_m"));
  } else {
    cs.fail("shape", "'beam.cross_section.shape' must be circle or rectangle, not '" + shape + "'");
  }
  b.density_kg_m3 = beam.number("density_kg_m3");
  b.youngs_modulus_pa = beam.number("youngs_modulus_pa");
  b.elements = beam.integer_or("elements", 8);
  b.clamp_angle_rad = beam.number_or("clamp_angle_deg", 0.0) * M_PI / 180.0;

  if (auto tip = top.optional_section("tip_body", {"mass_kg", "com_offset_m", "inertia_kg_m2",
                                                   "mass_tolerance_kg"})) {
    ancf::TipBodySpec t;
    t.mass_kg = tip->number("mass_kg");
    t.com_offset_m = tip->vector2_or("com_offset_m", Eigen::Vector2d::Zero());
    t.inertia_kg_m2 = tip->number_or("inertia_kg_m2", 0.0);
    b.tip_body = t;
  }
  b.marker_offset_m = top.vector2_or("marker_offset_m", Eigen::Vector2d::Zero());
  b.gravity_m_s2 = Eigen::Vector2d(0.0, -top.number_or("gravity_m_s2", 9.81));
  read_damping_section(top, &b.damping);
  if (auto in = top.optional_section("initial", {"shape", "tip_force_n", "tip_velocity_m_s"})) {
    const std::string s = in->text("shape");
    if (s == "straight") {
      ex.initial.shape = ancf::InitialCondition::Shape::kStraight;
    } else if (s == "static_tip_force") {
      ex.initial.shape = ancf::InitialCondition::Shape::kStaticTipForce;
      ex.initial.tip_force_n = in->numbers("tip_force_n", 2);
    } else if (s == "tip_velocity") {
      ex.initial.shape = ancf::InitialCondition::Shape::kTipVelocity;
      ex.initial.tip_velocity_m_s = in->numbers("tip_velocity_m_s", 2);
    } else {
      in->fail("shape", "'initial.shape' must be straight, static_tip_force or tip_velocity, not '" + s + "'");
    }
  }
  read_simulation_section(top, &ex.simulation);
  try {
    b.validate();
  } catch (const std::exception& e) {
    throw InputError(file, e.what());
  }
  return ex;
}

}  // namespace flexid::app
