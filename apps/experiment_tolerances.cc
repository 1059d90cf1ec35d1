#include "experiment_tolerances.h"

#include <cmath>

#include "input_error.h"
#include "yaml_section.h"

namespace flexid::app {

namespace {
double tolerance(const std::string& file, const YAML::Node& parent, const std::string& where, const std::string& key) {
  if (!parent || !parent.IsMap() || !parent[key]) return 0.0;
  const YAML::Node n = parent[key];
  const int line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(file, line, "'" + where + key + "' must be a number");
  }
  if (!(std::isfinite(v) && v >= 0)) throw InputError(file, line, "'" + where + key + "' must be a non-negative number");
  return v;
}
}  // namespace

identify::SpecTolerances read_experiment_tolerances(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  identify::SpecTolerances t;
  const YAML::Node beam = root["beam"];
  t.length_m = tolerance(file, beam, "beam.", "length_tolerance_m");
  t.density_kg_m3 = tolerance(file, beam, "beam.", "density_tolerance_kg_m3");
  if (beam && beam.IsMap()) {
    const YAML::Node cs = beam["cross_section"];
    t.diameter_m = tolerance(file, cs, "beam.cross_section.", "diameter_tolerance_m");
    t.width_m = tolerance(file, cs, "beam.cross_section.", "width_tolerance_m");
    t.thickness_m = tolerance(file, cs, "beam.cross_section.", "thickness_tolerance_m");
  }
  t.tip_mass_kg = tolerance(file, root["tip_body"], "tip_body.", "mass_tolerance_kg");
  return t;
}

}  // namespace flexid::app
