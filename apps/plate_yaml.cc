#include "plate_yaml.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "atomic_file.h"
#include "experiment_yaml.h"
#include "flexid/ancf/errors.h"
#include "input_error.h"
#include "yaml_section.h"

namespace flexid::app {

namespace {
Eigen::Vector3d vector3_or(const YamlSection& s, const std::string& key, const Eigen::Vector3d& fallback) {
  return s.has(key) ? Eigen::Vector3d(s.numbers(key, 3)) : fallback;
}
}  // namespace

bool is_plate_experiment(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  return root.IsMap() && root["plate"];
}

ancf::PlateExperiment read_plate_experiment(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  const YamlSection top(file, root, "",
                        {"plate", "tip_body", "marker_offset_m", "marker_attachment_m", "gravity_m_s2", "damping",
                         "initial", "simulation", "description", "fit"});
  ancf::PlateExperiment ex;
  ancf::PlateSpec& p = ex.plate;
  const YamlSection plate =
      top.section("plate", {"length_m", "width_m", "thickness_m", "density_kg_m3", "youngs_modulus_pa", "poisson_ratio",
                            "E11_pa", "E22_pa", "E12_pa", "nu12", "mesh", "clamped_edge"});
  p.length_m = plate.number("length_m");
  p.width_m = plate.number("width_m");
  p.thickness_m = plate.number("thickness_m");
  p.density_kg_m3 = plate.number("density_kg_m3");
  if (plate.has("E11_pa")) {
    if (plate.has("youngs_modulus_pa")) plate.fail("E11_pa", "give youngs_modulus_pa or E11_pa/E22_pa/E12_pa/nu12, not both");
    p.material = {plate.number("E11_pa"), plate.number("E22_pa"), plate.number("E12_pa"), plate.number("nu12")};
  } else {
    const double nu = plate.number_or("poisson_ratio", 0.3);
    if (!(nu > -1.0 && nu < 0.5)) plate.fail("poisson_ratio", "'plate.poisson_ratio' must be in (-1, 0.5)");
    p.material = ancf::PlateMaterial::isotropic(plate.number("youngs_modulus_pa"), nu);
  }
  if (plate.has("mesh")) {
    const Eigen::VectorXd m = plate.numbers("mesh", 2);
    if (m[0] != std::floor(m[0]) || m[1] != std::floor(m[1]))
      plate.fail("mesh", "'plate.mesh' must be two whole numbers [along the length, across the width]");
    p.elements_x = static_cast<int>(m[0]);
    p.elements_y = static_cast<int>(m[1]);
  }
  const std::string edge = plate.text_or("clamped_edge", "x_min");
  if (edge != "x_min") plate.fail("clamped_edge", "'plate.clamped_edge' must be x_min (the edge x = 0, width_m long)");

  if (auto tip = top.optional_section("tip_body", {"mass_kg", "attachment_m", "com_offset_m", "inertia_kg_m2"})) {
    ancf::PlateTipBodySpec t;
    t.mass_kg = tip->number("mass_kg");
    t.attachment_m = tip->number_or("attachment_m", 0.0);
    t.com_offset_m = vector3_or(*tip, "com_offset_m", Eigen::Vector3d::Zero());
    if (tip->has("inertia_kg_m2")) {
      const YAML::Node n = tip->node()["inertia_kg_m2"];
      if (n.IsSequence() && n.size() == 9) {
        const Eigen::VectorXd v = tip->numbers("inertia_kg_m2", 9);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) t.inertia_kg_m2(i, j) = v[3 * i + j];
      } else {
        t.inertia_kg_m2 = Eigen::Vector3d(tip->numbers("inertia_kg_m2", 3)).asDiagonal();
      }
    }
    p.tip_body = t;
  }
  p.marker_attachment_m = top.number_or("marker_attachment_m", 0.0);
  p.marker_offset_m = vector3_or(top, "marker_offset_m", Eigen::Vector3d::Zero());
  if (top.has("gravity_m_s2") && top.node()["gravity_m_s2"].IsSequence()) {
    p.gravity_m_s2 = top.numbers("gravity_m_s2", 3);
  } else {
    p.gravity_m_s2 = Eigen::Vector3d(0.0, -top.number_or("gravity_m_s2", 9.81), 0.0);
  }
  read_damping_section(top, &p.damping);
  if (auto in = top.optional_section("initial", {"shape", "tip_force_n", "tip_velocity_m_s"})) {
    const std::string s = in->text("shape");
    if (s == "flat" || s == "straight") {
      ex.initial.shape = ancf::PlateInitialCondition::Shape::kFlat;
    } else if (s == "static_tip_force") {
      ex.initial.shape = ancf::PlateInitialCondition::Shape::kStaticTipForce;
      ex.initial.tip_force_n = in->numbers("tip_force_n", 3);
    } else if (s == "tip_velocity") {
      ex.initial.shape = ancf::PlateInitialCondition::Shape::kTipVelocity;
      ex.initial.tip_velocity_m_s = in->numbers("tip_velocity_m_s", 3);
    } else {
      in->fail("shape", "'initial.shape' must be flat, static_tip_force or tip_velocity, not '" + s + "'");
    }
  }
  read_simulation_section(top, &ex.simulation);
  try {
    p.validate();
  } catch (const std::exception& e) {
    throw InputError(file, e.what());
  }
  return ex;
}

void simulate_plate_experiment(const std::string& file, const std::string& output) {
  const ancf::PlateExperiment ex = read_plate_experiment(file);
  ancf::IntegratorSummary summary;
  ancf::PlateMarkerPath<double> path;
  try {
    path = ancf::simulate_plate_marker(ex, &summary);
  } catch (const ancf::SimulationError& e) {
    throw InputError(file, e.what());
  }
  auto write = [&](std::ostream& out) {
    out << "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s\n";
    char line[220];
    for (size_t i = 0; i < path.t_s.size(); ++i) {
      const Eigen::Vector3d& x = path.position_m[i];
      const Eigen::Vector3d& v = path.velocity_m_s[i];
      std::snprintf(line, sizeof line, "%.6f,%.9e,%.9e,%.9e,%.6e,%.6e,%.6e\n", path.t_s[i], x.x(), x.y(), x.z(), v.x(),
                    v.y(), v.z());
      out << line;
    }
  };
  if (output.empty()) {
    write(std::cout);
  } else {
    AtomicFile f(output);
    write(f.stream());
    f.commit();
  }
  std::cerr << "flexid simulate: plate, " << summary.brief_report() << (output.empty() ? "" : "; wrote " + output)
            << std::endl;
}

}  // namespace flexid::app
