// The beam's sections of experiment.yaml: `beam:`, `tip_body:`, the marker, gravity, the tolerances.
#include <cmath>

#include "experiment_sections.h"

namespace flexid::app {

const std::vector<std::string> kBeamTopKeys = {"beam",    "tip_body",   "marker_offset_m", "gravity_m_s2", "damping",
                                               "initial", "simulation", "description",     "fit",
                                               "measurement"};

double read_tolerance(const YamlSection& s, const std::string& key, const std::string& where) {
  if (!s.has(key)) return identify::kToleranceNotGiven;
  const double v = s.number(key);
  if (!(v >= 0.0) || !std::isfinite(v)) s.fail(key, "'" + where + key + "' must be a non-negative number");
  return v;
}

namespace {

ancf::CrossSection read_section(const YamlSection& beam, identify::SpecTolerances* tol) {
  const YamlSection cs = beam.section("cross_section", {"shape", "diameter_m", "width_m", "thickness_m",
                                                        "diameter_tolerance_m", "width_tolerance_m",
                                                        "thickness_tolerance_m"});
  const std::string shape = cs.text("shape");
  tol->diameter_m = read_tolerance(cs, "diameter_tolerance_m", "beam.cross_section.");
  tol->width_m = read_tolerance(cs, "width_tolerance_m", "beam.cross_section.");
  tol->thickness_m = read_tolerance(cs, "thickness_tolerance_m", "beam.cross_section.");
  if (shape == "circle") return ancf::CrossSection::circle(cs.positive("diameter_m"));
  if (shape == "rectangle") return ancf::CrossSection::rectangle(cs.positive("width_m"), cs.positive("thickness_m"));
  cs.fail("shape", "'beam.cross_section.shape' must be circle or rectangle, not '" + shape + "'");
}

}  // namespace

ancf::CantileverSpec read_beam_spec(const YamlSection& top, identify::SpecTolerances* tol) {
  ancf::CantileverSpec b;
  const YamlSection beam = top.section("beam", {"length_m", "cross_section", "density_kg_m3", "youngs_modulus_pa",
                                                "elements", "clamp_angle_deg", "length_tolerance_m",
                                                "density_tolerance_kg_m3"});
  b.length_m = beam.positive("length_m");
  b.section = read_section(beam, tol);
  b.density_kg_m3 = beam.positive("density_kg_m3");
  b.youngs_modulus_pa = beam.positive("youngs_modulus_pa");
  b.elements = beam.integer_in_or("elements", 1, 4096, 8);
  b.clamp_angle_rad = beam.number_or("clamp_angle_deg", 0.0) * M_PI / 180.0;
  tol->length_m = read_tolerance(beam, "length_tolerance_m", "beam.");
  tol->density_kg_m3 = read_tolerance(beam, "density_tolerance_kg_m3", "beam.");
  if (auto tip = top.optional_section("tip_body", {"mass_kg", "com_offset_m", "inertia_kg_m2", "mass_tolerance_kg",
                                                   "com_offset_tolerance_m", "inertia_tolerance_kg_m2"})) {
    ancf::TipBodySpec t;
    t.mass_kg = tip->non_negative("mass_kg");
    t.com_offset_m = tip->vector2_or("com_offset_m", Eigen::Vector2d::Zero());
    t.inertia_kg_m2 = tip->non_negative_or("inertia_kg_m2", 0.0);
    tol->tip_mass_kg = read_tolerance(*tip, "mass_tolerance_kg", "tip_body.");
    tol->tip_offset_m = read_tolerance(*tip, "com_offset_tolerance_m", "tip_body.");
    tol->tip_inertia_kg_m2 = read_tolerance(*tip, "inertia_tolerance_kg_m2", "tip_body.");
    b.tip_body = t;
  }
  b.marker_offset_m = top.vector2_or("marker_offset_m", Eigen::Vector2d::Zero());
  b.gravity_m_s2 = Eigen::Vector2d(0.0, -top.number_or("gravity_m_s2", 9.81));
  return b;
}

void read_measurement_section(const YamlSection& top, identify::SpecTolerances* tol) {
  const auto m = top.optional_section(
      "measurement", {"scale_tolerance", "origin_tolerance_m", "angle_tolerance_deg", "frame_rate_tolerance",
                      "focal_length_tolerance", "principal_point_tolerance_px", "distortion_tolerance",
                      "camera_position_tolerance_m", "camera_angle_tolerance_deg"});
  if (!m) return;
  tol->scale = read_tolerance(*m, "scale_tolerance", "measurement.");
  tol->origin_m = read_tolerance(*m, "origin_tolerance_m", "measurement.");
  tol->angle_rad = read_tolerance(*m, "angle_tolerance_deg", "measurement.") * M_PI / 180.0;
  tol->frame_rate = read_tolerance(*m, "frame_rate_tolerance", "measurement.");
  // A perspective camera's (a fit in its pixels).
  tol->focal_length = read_tolerance(*m, "focal_length_tolerance", "measurement.");
  tol->principal_point_px = read_tolerance(*m, "principal_point_tolerance_px", "measurement.");
  tol->distortion = read_tolerance(*m, "distortion_tolerance", "measurement.");
  tol->camera_position_m = read_tolerance(*m, "camera_position_tolerance_m", "measurement.");
  tol->camera_angle_rad = read_tolerance(*m, "camera_angle_tolerance_deg", "measurement.") * M_PI / 180.0;
}

}  // namespace flexid::app
