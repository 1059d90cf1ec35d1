// The fit's measurement model for one perspective camera: the simulated marker projected into the
// camera (the tracker's camera model) and compared with the tracked pixels.
#pragma once

#include <memory>

#include "flexid/identify/observation.h"
#include "flexid/tracker/perspective_camera.h"

namespace flexid::app {

/// identify::Observation over tracker::PerspectiveCamera: measured (u_px, v_px), predicted
/// project(p), its exact 2 x 3 Jacobian; residuals in metres at reference_m (the camera's
/// pixels_per_metre there), the target's distance: depth changes of the target do not bias the fit.
std::unique_ptr<identify::Observation> camera_observation(const tracker::PerspectiveCamera& camera,
                                                          const Eigen::Vector3d& reference_m);

}  // namespace flexid::app
