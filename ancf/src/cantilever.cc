#include "flexid/ancf/cantilever.h"

#include <cmath>
#include <string>

#include "flexid/ancf/errors.h"

namespace flexid::ancf {

CrossSection CrossSection::circle(double diameter_m) {
  CrossSection c;
  c.shape = Shape::kCircle;
  c.diameter_m = diameter_m;
  return c;
}

CrossSection CrossSection::rectangle(double width_m, double thickness_m) {
  CrossSection c;
  c.shape = Shape::kRectangle;
  c.width_m = width_m;
  c.thickness_m = thickness_m;
  return c;
}

double CrossSection::area_m2() const {
  if (shape == Shape::kCircle) return M_PI * diameter_m * diameter_m / 4.0;
  return width_m * thickness_m;
}

double CrossSection::second_moment_m4() const {
  if (shape == Shape::kCircle) return M_PI * std::pow(diameter_m, 4) / 64.0;
  return width_m * std::pow(thickness_m, 3) / 12.0;
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw ModelError(what);
}
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

void CantileverSpec::validate() const {
  require(positive(length_m), "beam length_m must be a positive number");
  if (section.shape == CrossSection::Shape::kCircle) {
    require(positive(section.diameter_m), "cross_section diameter_m must be a positive number");
  } else {
    require(positive(section.width_m), "cross_section width_m must be a positive number");
    require(positive(section.thickness_m), "cross_section thickness_m must be a positive number");
  }
  require(positive(density_kg_m3), "beam density_kg_m3 must be a positive number");
  require(positive(youngs_modulus_pa), "beam youngs_modulus_pa must be a positive number");
  require(elements >= 1 && elements <= 4096, "beam elements must be between 1 and 4096");
  if (tip_body) {
    require(std::isfinite(tip_body->mass_kg) && tip_body->mass_kg >= 0.0, "tip_body mass_kg must be >= 0");
    require(tip_body->com_offset_m.allFinite(), "tip_body com_offset_m must be finite");
    require(std::isfinite(tip_body->inertia_kg_m2) && tip_body->inertia_kg_m2 >= 0.0,
            "tip_body inertia_kg_m2 must be >= 0");
  }
  require(marker_offset_m.allFinite(), "marker_offset_m must be finite");
  require(gravity_m_s2.allFinite(), "gravity must be finite");
  require(std::isfinite(damping.alpha_per_s) && damping.alpha_per_s >= 0.0, "damping alpha_per_s must be >= 0");
  require(std::isfinite(damping.beta_s) && damping.beta_s >= 0.0, "damping beta_s must be >= 0");
  require(std::isfinite(clamp_angle_rad), "clamp angle must be finite");
  require(integration.axial_points >= 1 && integration.axial_points <= 5 && integration.bending_points >= 1 &&
              integration.bending_points <= 5,
          "Gauss points per element must be between 1 and 5");
}

}  // namespace flexid::ancf
