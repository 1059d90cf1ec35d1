// The standard uncertainties (1 sigma) of what an experiment states and a measurement assumes: the
// type B inputs of the uncertainty budget (uncertainty.h). A tolerance not given takes a stated
// default (input_tolerances() says which); 0 says the value is exact.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "flexid/ancf/cantilever.h"
#include "flexid/ancf/plate.h"

namespace flexid::identify {

/// "Not given": the default applies.
inline constexpr double kToleranceNotGiven = std::numeric_limits<double>::quiet_NaN();

/// 1 sigma of each input, in its unit; NaN (kToleranceNotGiven) = the default, 0 = exact. Defaults
/// (docs/uncertainty.md): length 0.1 %, diameter / width / thickness 0.2 %, density 0.5 %, tip mass
/// 0.1 %, tip centre-of-mass offset 0.5 mm per component, tip inertia 5 %; the calibration's scale
/// 0.1 %, its origin 0.1 mm per axis, its angle 0.1 degree; the frame rate 50 ppm. A perspective
/// camera's (a fit in its pixels): focal length 0.2 %, principal point 1 px per axis, distortion 5 %
/// of its coefficients, the camera's position 1 mm per world axis, its orientation 0.1 degree about
/// each of its axes.
struct SpecTolerances {
  double length_m = kToleranceNotGiven;
  double diameter_m = kToleranceNotGiven;
  double width_m = kToleranceNotGiven;
  double thickness_m = kToleranceNotGiven;
  double density_kg_m3 = kToleranceNotGiven;
  double tip_mass_kg = kToleranceNotGiven;
  double tip_offset_m = kToleranceNotGiven;       ///< each component of the tip body's centre-of-mass offset
  double tip_inertia_kg_m2 = kToleranceNotGiven;  ///< of the tip body's rotary inertia (the plate: each diagonal entry)
  double scale = kToleranceNotGiven;              ///< relative, of the calibration's metres per unit
  double origin_m = kToleranceNotGiven;           ///< each axis of the calibration's origin
  double angle_rad = kToleranceNotGiven;          ///< the calibration's rotation about the world z axis
  double frame_rate = kToleranceNotGiven;         ///< relative, of the frames per second
  double focal_length = kToleranceNotGiven;       ///< relative, of fx and fy together
  double principal_point_px = kToleranceNotGiven; ///< each axis of the principal point
  double distortion = kToleranceNotGiven;         ///< relative, of every distortion coefficient together
  double camera_position_m = kToleranceNotGiven;  ///< each world axis of the camera's centre
  double camera_angle_rad = kToleranceNotGiven;   ///< the camera's rotation about each of its own axes

  /// Throws std::invalid_argument naming the first tolerance that is negative or infinite.
  void validate() const;
  /// Every input exact (all 0): what a computation that needs no sensitivity passes.
  static SpecTolerances exact();
};

/// One input of the budget: its name (the experiment.yaml key it stands for, without "_tolerance"),
/// the nominal value and its standard uncertainty as resolved.
struct InputTolerance {
  std::string name;       ///< "length_m", "diameter_m", "tip_offset_t_m", "scale", "frame_rate", ...
  std::string unit;       ///< "m", "kg/m^3", "1" (relative), "rad"
  double value = 0.0;     ///< the nominal value (1 for a relative input)
  double std = 0.0;       ///< 1 sigma in `unit`
  bool defaulted = false; ///< true: the tolerance was not given and `std` is the default
  std::string rule;       ///< how the default was made ("0.1 % of the value"); "" when given
};

/// The structure's inputs: the beam's length, density, diameter (or width and thickness) and tip
/// body (mass, offset along t and n, inertia); the plate's length, width, thickness, density and
/// tip body (mass, offset along t, n, w, inertia). Only inputs the experiment has (no tip body: none
/// of its inputs).
std::vector<InputTolerance> spec_input_tolerances(const ancf::CantileverSpec& spec, const SpecTolerances& tolerances);
std::vector<InputTolerance> spec_input_tolerances(const ancf::PlateSpec& spec, const SpecTolerances& tolerances);
/// The measurement's inputs for world coordinates of `dimensions` axes: scale, origin per axis
/// ("origin_x_m", ...), angle, and the frame rate; with camera pixels (world false) only the frame rate.
std::vector<InputTolerance> measurement_input_tolerances(const SpecTolerances& tolerances, int dimensions, bool world);

/// A perspective camera's inputs (a fit in its pixels): "focal_length" (relative), "principal_point_u_px",
/// "principal_point_v_px", "distortion" (relative; only with_distortion), "camera_position_{x,y,z}_m",
/// "camera_angle_{x,y,z}_rad" (about the camera's axes, its centre fixed).
std::vector<InputTolerance> camera_input_tolerances(const SpecTolerances& tolerances, bool with_distortion);

/// The spec with input `name` moved by delta (in the input's unit). Throws std::invalid_argument for
/// a name spec_input_tolerances() does not list.
void perturb_spec(ancf::CantileverSpec* spec, const std::string& name, double delta);
void perturb_spec(ancf::PlateSpec* spec, const std::string& name, double delta);

}  // namespace flexid::identify
