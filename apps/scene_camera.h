// A structure's geometry (structure_geometry.h) seen by the footage's camera: the calibration's planar
// map (an orthographic view of the x-y plane, the lens applied by the renderer) or one of its
// perspective cameras (projected with that camera's lens and pose: camera 1, or camera 2 of a pair).
#pragma once

#include <functional>

#include "flexid/tracker/camera_model.h"
#include "flexid/tracker/render.h"
#include "structure_geometry.h"

namespace flexid::app {

/// The target drawn on the marker: a light disk in a dark ring in the marker frame's t-n plane.
struct TargetLook {
  double diameter_m = 0.020;  ///< outer diameter
  double ring = 0.3;          ///< ring width / outer radius
};

class SceneCamera {
 public:
  /// `lens`: the renderer's own distortion of ideal pixels (the planar form; identity otherwise).
  /// `camera`: which of a perspective calibration's cameras films (0: camera 1, 1: camera 2).
  SceneCamera(const tracker::CameraCalibration& calibration, std::function<cv::Point2d(cv::Point2d)> lens,
              size_t camera = 0);

  bool perspective() const { return calibration_.is_perspective(); }
  /// Where the footage shows world point w (lens included) [px].
  cv::Point2d footage_pixel(const Eigen::Vector3d& w) const;
  /// The primitives of one instant, in the renderer's input coordinates.
  tracker::RenderScene scene(const StructureGeometry& geometry, const TargetLook& target) const;

 private:
  cv::Point2d render_pixel(const Eigen::Vector3d& w) const;
  void add_target(const ancf::Frame& f, const TargetLook& look, tracker::RenderScene* s) const;

  const tracker::PerspectiveCamera& perspective_camera() const { return calibration_.cameras.at(camera_); }

  tracker::CameraCalibration calibration_;
  size_t camera_ = 0;
  std::function<cv::Point2d(cv::Point2d)> lens_;
};

}  // namespace flexid::app
