// The plate's sections of experiment.yaml: `plate:`, `tip_body:`, the marker, gravity.
#include <cmath>

#include "experiment_sections.h"

namespace flexid::app {

const std::vector<std::string> kPlateTopKeys = {"plate",   "tip_body",   "marker_offset_m", "marker_attachment_m",
                                                "gravity_m_s2", "damping", "initial", "simulation",
                                                "description", "fit", "measurement"};

namespace {
Eigen::Vector3d vector3_or(const YamlSection& s, const std::string& key, const Eigen::Vector3d& fallback) {
  return s.has(key) ? Eigen::Vector3d(s.numbers(key, 3)) : fallback;
}
}  // namespace

ancf::PlateSpec read_plate_spec(const YamlSection& top, identify::SpecTolerances* tol) {
  ancf::PlateSpec p;
  const YamlSection plate =
      top.section("plate", {"length_m", "width_m", "thickness_m", "density_kg_m3", "youngs_modulus_pa", "poisson_ratio",
                            "E11_pa", "E22_pa", "E12_pa", "nu12", "mesh", "clamped_edge", "length_tolerance_m",
                            "width_tolerance_m", "thickness_tolerance_m", "density_tolerance_kg_m3"});
  tol->length_m = read_tolerance(plate, "length_tolerance_m", "plate.");
  tol->width_m = read_tolerance(plate, "width_tolerance_m", "plate.");
  tol->thickness_m = read_tolerance(plate, "thickness_tolerance_m", "plate.");
  tol->density_kg_m3 = read_tolerance(plate, "density_tolerance_kg_m3", "plate.");
  p.length_m = plate.positive("length_m");
  p.width_m = plate.positive("width_m");
  p.thickness_m = plate.positive("thickness_m");
  p.density_kg_m3 = plate.positive("density_kg_m3");
  if (plate.has("E11_pa")) {
    if (plate.has("youngs_modulus_pa")) plate.fail("E11_pa", "give youngs_modulus_pa or E11_pa/E22_pa/E12_pa/nu12, not both");
    p.material = {plate.positive("E11_pa"), plate.positive("E22_pa"), plate.positive("E12_pa"),
                  plate.number_in("nu12", -1.0, YamlSection::kInf, true)};
  } else {
    const double nu = plate.has("poisson_ratio") ? plate.number_in("poisson_ratio", -1.0, 0.5, true, true) : 0.3;
    p.material = ancf::PlateMaterial::isotropic(plate.positive("youngs_modulus_pa"), nu);
  }
  if (plate.has("mesh")) {
    const Eigen::VectorXd m = plate.numbers("mesh", 2);
    if (m[0] != std::floor(m[0]) || m[1] != std::floor(m[1]) || m.minCoeff() < 1 || m.maxCoeff() > 64)
      plate.fail("mesh", "'plate.mesh' must be two whole numbers in [1, 64] (elements along the length, across the "
                         "width), not [" + plate.node()["mesh"][0].Scalar() + ", " + plate.node()["mesh"][1].Scalar() + "]");
    p.elements_x = static_cast<int>(m[0]);
    p.elements_y = static_cast<int>(m[1]);
  }
  const std::string edge = plate.text_or("clamped_edge", "x_min");
  if (edge != "x_min") plate.fail("clamped_edge", "'plate.clamped_edge' must be x_min (the edge x = 0, width_m long)");

  if (auto tip = top.optional_section("tip_body", {"mass_kg", "attachment_m", "com_offset_m", "inertia_kg_m2",
                                                   "mass_tolerance_kg", "com_offset_tolerance_m",
                                                   "inertia_tolerance_kg_m2"})) {
    tol->tip_mass_kg = read_tolerance(*tip, "mass_tolerance_kg", "tip_body.");
    tol->tip_offset_m = read_tolerance(*tip, "com_offset_tolerance_m", "tip_body.");
    tol->tip_inertia_kg_m2 = read_tolerance(*tip, "inertia_tolerance_kg_m2", "tip_body.");
    ancf::PlateTipBodySpec t;
    t.mass_kg = tip->positive("mass_kg");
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
  return p;
}

}  // namespace flexid::app
