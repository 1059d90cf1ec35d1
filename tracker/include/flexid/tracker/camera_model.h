// The camera model: the planar calibration of interface.md, optionally behind an OpenCV lens model
// (camera_matrix, dist_coeffs) from a checkerboard calibration; or one or two perspective cameras.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "flexid/tracker/calibration.h"
#include "flexid/tracker/perspective_camera.h"

namespace flexid::tracker {

/// OpenCV's pinhole camera with lens distortion (k1 k2 p1 p2 [k3 ...]). "Ideal" pixels are where an
/// undistorted camera with the same camera matrix would see a point.
struct LensModel {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  std::vector<double> dist_coeffs;  ///< 4, 5, 8, 12 or 14 numbers (OpenCV's order)

  /// Throws std::invalid_argument for a singular matrix or a wrong number of coefficients.
  void validate() const;
  /// Footage pixel -> ideal pixel (iterated to 1e-12 px).
  cv::Point2d undistort(cv::Point2d distorted_px) const;
  /// Ideal pixel -> footage pixel.
  cv::Point2d distort(cv::Point2d ideal_px) const;
};

/// Footage pixel <-> world metres, in one of two forms:
///  - planar (`cameras` empty): undistort (when a lens model is present), then the planar map
///    (whose origin_px is then in ideal pixels); an orthographic view of the world x-y plane;
///  - perspective (`cameras` holds 1 camera, or 2 for a stereo pair; `planar` and `lens` unused):
///    camera 1 (cameras[0]) sees the world through PerspectiveCamera's model, and a footage pixel of
///    camera 1 stands for where its ray meets the world plane z = 0.
struct CameraCalibration {
  PlanarCalibration planar;
  std::optional<LensModel> lens;
  std::vector<PerspectiveCamera> cameras;
  std::optional<double> reprojection_rms_px;  ///< informative (a calibration's fit), either form

  bool is_perspective() const { return !cameras.empty(); }
  /// Throws std::invalid_argument: the planar map and lens (planar form), or each camera and
  /// their count, 1 or 2 (perspective form).
  void validate() const;

  /// Footage pixel (camera 1's, when perspective) -> world (x, y): planar, the inverse map;
  /// perspective, camera 1's ray meeting z = 0 (throws std::invalid_argument when it does not).
  cv::Point2d image_to_world(cv::Point2d uv_px) const;
  /// World (x, y, 0) -> footage pixel.
  cv::Point2d world_to_image(cv::Point2d xy_m) const;
  /// World (x, y, z) -> footage pixel: planar, z is ignored (the orthographic view of the x-y
  /// plane); perspective, camera 1's projection (throws std::invalid_argument behind it).
  cv::Point2d world_to_image(const cv::Point3d& xyz_m) const;
  /// Footage pixels per metre of a small displacement at a world point. Planar: 1 / metres_per_px
  /// times the lens's local magnification there (the mean of the norms of d(footage pixel)/dx and
  /// d(footage pixel)/dy; exactly 1 / metres_per_px without a lens model); perspective: camera 1's
  /// PerspectiveCamera::pixels_per_metre.
  double pixels_per_metre(const cv::Point3d& xyz_m) const;
};

bool operator==(const LensModel& a, const LensModel& b);
bool operator==(const PlanarCalibration& a, const PlanarCalibration& b);
/// Field by field, exactly (for read(write(c)) == c).
bool operator==(const CameraCalibration& a, const CameraCalibration& b);
inline bool operator!=(const CameraCalibration& a, const CameraCalibration& b) { return !(a == b); }

}  // namespace flexid::tracker
