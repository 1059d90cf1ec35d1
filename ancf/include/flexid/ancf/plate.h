// The description of a plate experiment's structure: the plate, its material and mesh, the tip body.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "flexid/ancf/cantilever.h"
#include "flexid/ancf/plate_element.h"
#include "flexid/ancf/plate_material.h"

namespace flexid::ancf {

/// The rigid body on the plate's free edge. Offsets and axes are in the tip frame (t, n, w) at the
/// attachment point: t along the plate's length (dr/dp1), n its normal (+y when the plate lies flat in
/// the x-z plane), w across its width (dr/dp2, +z when flat): the beam's (t, n) with w = t x n.
struct PlateTipBodySpec {
  double mass_kg = 0.0;
  double attachment_m = 0.0;  ///< where on the free edge, across the width from its centre (world z) [m]
  Eigen::Vector3d com_offset_m = Eigen::Vector3d::Zero();        ///< centre of mass (t, n, w) [m]
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();       ///< about the centre of mass, (t, n, w) axes
};

/// A rectangular plate clamped along its edge x = 0 (all of its nodes' coordinates fixed: positions,
/// both slopes and the twist), lying undeformed in the x-z plane: p1 = x in [0, length] towards the
/// free edge, p2 = z + width / 2, z in [-width/2, width/2], so the world origin is the centre of the
/// clamped edge (interface.md: +x along the plate, +y up, +z = x cross y). Meshed with nx x ny equal
/// elements. SI units throughout.
struct PlateSpec {
  double length_m = 0.0;       ///< a: clamp to free edge, along x
  double width_m = 0.0;        ///< b: along z
  double thickness_m = 0.0;    ///< h
  double density_kg_m3 = 0.0;
  PlateMaterial material;
  int elements_x = 4;          ///< along the length
  int elements_y = 2;          ///< across the width
  std::optional<PlateTipBodySpec> tip_body;
  double marker_attachment_m = 0.0;                             ///< on the free edge, across from its centre
  Eigen::Vector3d marker_offset_m = Eigen::Vector3d::Zero();    ///< in the tip frame (t, n, w) there
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d(0.0, -9.81, 0.0);
  RayleighDamping damping;
  PlateIntegration integration;

  /// Throws ModelError naming the first field out of its range.
  void validate() const;
  double mass_per_area_kg_m2() const { return density_kg_m3 * thickness_m; }
  /// E11 [Pa], the Young's modulus a fit or an identification reports.
  double reference_youngs_modulus_pa() const { return material.E11_pa; }
  /// E11 = E, with E22 and E12 scaled by the same factor (an isotropic plate stays isotropic).
  void set_youngs_modulus_pa(double E) { material.scale_moduli(E / material.E11_pa); }
  /// Where the tip's force and velocity act: the tip body's attachment, else the marker's [m].
  double tip_attachment_m() const { return tip_body ? tip_body->attachment_m : marker_attachment_m; }
};

}  // namespace flexid::ancf
