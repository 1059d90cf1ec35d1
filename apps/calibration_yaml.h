// calibration.yaml (interface.md): the planar keys (optionally the lens model beside them), or the
// perspective cameras.
#pragma once

#include <string>

#include "flexid/tracker/camera_model.h"

namespace flexid::app {

/// Reads calibration.yaml strictly, in one of interface.md's two forms.
/// Planar: origin_px [u, v], metres_per_px, x_axis_deg (all three required); camera_matrix [[fx, s,
/// cx], [0, fy, cy], [0, 0, 1]] and dist_coeffs [k1, k2, p1, p2 (, k3 ...)] (together or not at all:
/// with them, origin_px is in undistorted pixels and `track` undistorts the target's centre first);
/// image_size_px and square_m are informative (written by `flexid calibrate`).
/// Perspective: `cameras:` a list of 1 or 2 mappings with name (optional), image_size_px [w, h]
/// (optional), camera_matrix (no skew), dist_coeffs (0, 4, 5, 8, 12 or 14 numbers; [] for none),
/// rotation (3 x 3, world -> camera) and translation_m [x, y, z] (X_c = R X_w + t); the planar keys
/// must then be absent. Either form: reprojection_rms_px (optional, kept in the result).
/// Throws InputError naming the file, line and key.
tracker::CameraCalibration read_calibration(const std::string& file);

/// The YAML text of a calibration in its form (perspective when c.cameras is not empty), numbers
/// in their shortest exact form so that read_calibration(file of calibration_yaml(c)) == c;
/// `comment` (may be empty) becomes a leading '#' line, and `extra` lines (already "key: value")
/// are appended.
std::string calibration_yaml(const tracker::CameraCalibration& c, const std::string& comment, const std::string& extra = "");

}  // namespace flexid::app
