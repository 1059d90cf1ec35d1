// The description of a planar cantilever experiment's structure: beam, cross-section, tip body.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "flexid/ancf/beam_element.h"

namespace flexid::ancf {

/// The beam's cross-section. Bending is in the x-y plane: for a rectangle, `thickness_m` is the
/// dimension in that plane and `width_m` the one out of it.
struct CrossSection {
  enum class Shape { kCircle, kRectangle };
  Shape shape = Shape::kCircle;
  double diameter_m = 0.0;   ///< circle
  double width_m = 0.0;      ///< rectangle, out of the bending plane
  double thickness_m = 0.0;  ///< rectangle, in the bending plane

  static CrossSection circle(double diameter_m);
  static CrossSection rectangle(double width_m, double thickness_m);
  double area_m2() const;           ///< A
  double second_moment_m4() const;  ///< I about the axis normal to the bending plane
};

/// The rigid body on the free end, in the tip frame (t along the end tangent, n = t rotated +90 deg).
struct TipBodySpec {
  double mass_kg = 0.0;
  Eigen::Vector2d com_offset_m = Eigen::Vector2d::Zero();  ///< centre of mass: (along t, along n)
  double inertia_kg_m2 = 0.0;                              ///< rotary inertia about the centre of mass
};

/// Rayleigh damping D = alpha M + beta K.
struct RayleighDamping {
  double alpha_per_s = 0.0;
  double beta_s = 0.0;
};

/// A cantilever: a uniform beam clamped at the world origin, its root slope along clamp_angle_rad
/// (counter-clockwise from +x), meshed with equal elements, an optional tip body, a tracked marker
/// point in the tip frame, gravity, Rayleigh damping. SI units throughout.
struct CantileverSpec {
  double length_m = 0.0;
  CrossSection section;
  double density_kg_m3 = 0.0;
  double youngs_modulus_pa = 0.0;
  int elements = 8;
  std::optional<TipBodySpec> tip_body;
  Eigen::Vector2d marker_offset_m = Eigen::Vector2d::Zero();  ///< (along t, along n) from the beam tip
  Eigen::Vector2d gravity_m_s2 = Eigen::Vector2d(0.0, -9.81);
  RayleighDamping damping;
  double clamp_angle_rad = 0.0;
  BeamIntegration integration;

  /// Throws ModelError naming the first field out of its range.
  void validate() const;
  double mass_per_length_kg_m() const { return density_kg_m3 * section.area_m2(); }
  /// E [Pa], the Young's modulus a fit or an identification reports.
  double reference_youngs_modulus_pa() const { return youngs_modulus_pa; }
  void set_youngs_modulus_pa(double E) { youngs_modulus_pa = E; }
};

}  // namespace flexid::ancf
