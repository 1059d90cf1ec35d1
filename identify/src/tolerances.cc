#include "flexid/identify/tolerances.h"

#include <cmath>
#include <stdexcept>

namespace flexid::identify {

SpecTolerances SpecTolerances::exact() {
  SpecTolerances t;
  t.length_m = t.diameter_m = t.width_m = t.thickness_m = t.density_kg_m3 = t.tip_mass_kg = t.tip_offset_m =
      t.tip_inertia_kg_m2 = t.scale = t.origin_m = t.angle_rad = t.frame_rate = 0.0;
  t.focal_length = t.principal_point_px = t.distortion = t.camera_position_m = t.camera_angle_rad = 0.0;
  return t;
}

namespace {

constexpr double kRelLength = 1e-3, kRelSection = 2e-3, kRelDensity = 5e-3, kRelTipMass = 1e-3, kRelInertia = 0.05;
constexpr double kTipOffsetM = 5e-4, kScale = 1e-3, kOriginM = 1e-4, kAngleRad = 0.1 * M_PI / 180.0,
                 kFrameRate = 5e-5;
constexpr double kFocalLength = 2e-3, kPrincipalPointPx = 1.0, kDistortion = 0.05, kCameraPositionM = 1e-3,
                 kCameraAngleRad = 0.1 * M_PI / 180.0;

std::string percent(double share) {
  const double p = share * 100.0;
  char b[32];
  std::snprintf(b, sizeof b, "%g %% of the value", p);
  return b;
}

// A relative default: share * |value|.
InputTolerance relative(const std::string& name, const std::string& unit, double value, double given, double share) {
  InputTolerance t{name, unit, value, given, false, ""};
  if (std::isnan(given)) {
    t.std = share * std::abs(value);
    t.defaulted = true;
    t.rule = percent(share);
  }
  return t;
}

InputTolerance absolute(const std::string& name, const std::string& unit, double value, double given, double fallback,
                        const std::string& rule) {
  InputTolerance t{name, unit, value, given, false, ""};
  if (std::isnan(given)) {
    t.std = fallback;
    t.defaulted = true;
    t.rule = rule;
  }
  return t;
}

const char* const kAxes[3] = {"t", "n", "w"};

}  // namespace

void SpecTolerances::validate() const {
  const std::pair<const char*, double> all[] = {
      {"length", length_m},         {"diameter", diameter_m}, {"width", width_m},
      {"thickness", thickness_m},   {"density", density_kg_m3}, {"tip mass", tip_mass_kg},
      {"tip offset", tip_offset_m}, {"tip inertia", tip_inertia_kg_m2}, {"scale", scale},
      {"origin", origin_m},         {"angle", angle_rad},     {"frame rate", frame_rate},
      {"focal length", focal_length}, {"principal point", principal_point_px}, {"distortion", distortion},
      {"camera position", camera_position_m}, {"camera angle", camera_angle_rad}};
  for (const auto& [name, v] : all)
    if (!std::isnan(v) && !(v >= 0.0 && std::isfinite(v)))
      throw std::invalid_argument(std::string("the ") + name + " tolerance must be a non-negative number");
}

std::vector<InputTolerance> spec_input_tolerances(const ancf::CantileverSpec& s, const SpecTolerances& t) {
  std::vector<InputTolerance> out;
  out.push_back(relative("length_m", "m", s.length_m, t.length_m, kRelLength));
  out.push_back(relative("density_kg_m3", "kg/m^3", s.density_kg_m3, t.density_kg_m3, kRelDensity));
  if (s.section.shape == ancf::CrossSection::Shape::kCircle) {
    out.push_back(relative("diameter_m", "m", s.section.diameter_m, t.diameter_m, kRelSection));
  } else {
    out.push_back(relative("width_m", "m", s.section.width_m, t.width_m, kRelSection));
    out.push_back(relative("thickness_m", "m", s.section.thickness_m, t.thickness_m, kRelSection));
  }
  if (const auto& tip = s.tip_body) {
    out.push_back(relative("tip_mass_kg", "kg", tip->mass_kg, t.tip_mass_kg, kRelTipMass));
    for (int k = 0; k < 2; ++k)
      out.push_back(absolute(std::string("tip_offset_") + kAxes[k] + "_m", "m", tip->com_offset_m[k], t.tip_offset_m,
                             kTipOffsetM, "0.5 mm"));
    out.push_back(relative("tip_inertia_kg_m2", "kg m^2", tip->inertia_kg_m2, t.tip_inertia_kg_m2, kRelInertia));
  }
  return out;
}

std::vector<InputTolerance> spec_input_tolerances(const ancf::PlateSpec& s, const SpecTolerances& t) {
  std::vector<InputTolerance> out;
  out.push_back(relative("length_m", "m", s.length_m, t.length_m, kRelLength));
  out.push_back(relative("width_m", "m", s.width_m, t.width_m, kRelLength));
  out.push_back(relative("thickness_m", "m", s.thickness_m, t.thickness_m, kRelSection));
  out.push_back(relative("density_kg_m3", "kg/m^3", s.density_kg_m3, t.density_kg_m3, kRelDensity));
  if (const auto& tip = s.tip_body) {
    out.push_back(relative("tip_mass_kg", "kg", tip->mass_kg, t.tip_mass_kg, kRelTipMass));
    for (int k = 0; k < 3; ++k)
      out.push_back(absolute(std::string("tip_offset_") + kAxes[k] + "_m", "m", tip->com_offset_m[k], t.tip_offset_m,
                             kTipOffsetM, "0.5 mm"));
    // The inertia as a factor: 1 +- the relative tolerance of its largest entry.
    const double j = tip->inertia_kg_m2.cwiseAbs().maxCoeff();
    out.push_back(relative("tip_inertia_kg_m2", "kg m^2", j, t.tip_inertia_kg_m2, kRelInertia));
  }
  return out;
}

std::vector<InputTolerance> measurement_input_tolerances(const SpecTolerances& t, int dimensions, bool world) {
  std::vector<InputTolerance> out;
  if (world) {
    out.push_back(relative("scale", "1", 1.0, t.scale, kScale));
    const char* axes[3] = {"origin_x_m", "origin_y_m", "origin_z_m"};
    for (int k = 0; k < dimensions; ++k) out.push_back(absolute(axes[k], "m", 0.0, t.origin_m, kOriginM, "0.1 mm"));
    out.push_back(absolute("angle_rad", "rad", 0.0, t.angle_rad, kAngleRad, "0.1 degree"));
  }
  out.push_back(relative("frame_rate", "1", 1.0, t.frame_rate, kFrameRate));
  return out;
}

std::vector<InputTolerance> camera_input_tolerances(const SpecTolerances& t, bool with_distortion) {
  std::vector<InputTolerance> out;
  out.push_back(relative("focal_length", "1", 1.0, t.focal_length, kFocalLength));
  for (const char* name : {"principal_point_u_px", "principal_point_v_px"})
    out.push_back(absolute(name, "px", 0.0, t.principal_point_px, kPrincipalPointPx, "1 px"));
  if (with_distortion) out.push_back(relative("distortion", "1", 1.0, t.distortion, kDistortion));
  for (const char* name : {"camera_position_x_m", "camera_position_y_m", "camera_position_z_m"})
    out.push_back(absolute(name, "m", 0.0, t.camera_position_m, kCameraPositionM, "1 mm"));
  for (const char* name : {"camera_angle_x_rad", "camera_angle_y_rad", "camera_angle_z_rad"})
    out.push_back(absolute(name, "rad", 0.0, t.camera_angle_rad, kCameraAngleRad, "0.1 degree"));
  return out;
}

namespace {
[[noreturn]] void unknown_input(const std::string& name) {
  throw std::invalid_argument("perturb_spec: no input '" + name + "'");
}
}  // namespace

void perturb_spec(ancf::CantileverSpec* s, const std::string& name, double d) {
  if (name == "length_m") {
    s->length_m += d;
  } else if (name == "density_kg_m3") {
    s->density_kg_m3 += d;
  } else if (name == "diameter_m") {
    s->section = ancf::CrossSection::circle(s->section.diameter_m + d);
  } else if (name == "width_m") {
    s->section = ancf::CrossSection::rectangle(s->section.width_m + d, s->section.thickness_m);
  } else if (name == "thickness_m") {
    s->section = ancf::CrossSection::rectangle(s->section.width_m, s->section.thickness_m + d);
  } else if (s->tip_body && name == "tip_mass_kg") {
    s->tip_body->mass_kg += d;
  } else if (s->tip_body && name == "tip_offset_t_m") {
    s->tip_body->com_offset_m[0] += d;
  } else if (s->tip_body && name == "tip_offset_n_m") {
    s->tip_body->com_offset_m[1] += d;
  } else if (s->tip_body && name == "tip_inertia_kg_m2") {
    s->tip_body->inertia_kg_m2 += d;
  } else {
    unknown_input(name);
  }
}

void perturb_spec(ancf::PlateSpec* s, const std::string& name, double d) {
  if (name == "length_m") {
    s->length_m += d;
  } else if (name == "width_m") {
    // The attachments across the width keep their place relative to it (a corner stays a corner).
    const double k = (s->width_m + d) / s->width_m;
    s->width_m += d;
    s->marker_attachment_m *= k;
    if (s->tip_body) s->tip_body->attachment_m *= k;
  } else if (name == "thickness_m") {
    s->thickness_m += d;
  } else if (name == "density_kg_m3") {
    s->density_kg_m3 += d;
  } else if (s->tip_body && name == "tip_mass_kg") {
    s->tip_body->mass_kg += d;
  } else if (s->tip_body && name.rfind("tip_offset_", 0) == 0 && name.size() == 14) {
    const char axis = name[11];
    s->tip_body->com_offset_m[axis == 't' ? 0 : axis == 'n' ? 1 : 2] += d;
  } else if (s->tip_body && name == "tip_inertia_kg_m2") {
    const double j = s->tip_body->inertia_kg_m2.cwiseAbs().maxCoeff();
    if (j > 0) s->tip_body->inertia_kg_m2 *= 1.0 + d / j;
  } else {
    unknown_input(name);
  }
}

}  // namespace flexid::identify
