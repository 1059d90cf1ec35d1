// calibration.yaml (interface.md): the planar keys, and optionally the lens model beside them.
#pragma once

#include <string>

#include "flexid/tracker/camera_model.h"

namespace flexid::app {

/// Reads calibration.yaml strictly. Keys: origin_px [u, v], metres_per_px, x_axis_deg (all three
/// required); camera_matrix [[fx, s, cx], [0, fy, cy], [0, 0, 1]] and dist_coeffs [k1, k2, p1, p2
/// (, k3 ...)] (together or not at all: with them, origin_px is in undistorted pixels and `track`
/// undistorts the target's centre first); image_size_px, reprojection_rms_px and square_m are
/// informative (written by `flexid calibrate`). Throws InputError naming the file, line and key.
tracker::CameraCalibration read_calibration(const std::string& file);

/// The YAML text of a calibration; `comment` (may be empty) becomes a leading '#' line, and
/// `extra` lines (already "key: value") are appended.
std::string calibration_yaml(const tracker::CameraCalibration& c, const std::string& comment, const std::string& extra = "");

}  // namespace flexid::app
