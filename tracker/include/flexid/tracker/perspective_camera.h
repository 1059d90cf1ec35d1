// A perspective camera looking at the world frame: interface.md's `cameras:` entry.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace flexid::tracker {

/// A pinhole camera with OpenCV lens distortion looking at the world frame:
///   X_c = R X_w + t,   pixel = OpenCV projectPoints(X_c) with camera_matrix and dist_coeffs
/// (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tau_x tau_y]]]]). Lengths in metres, pixels as OpenCV
/// (u right, v down, the centre of the top-left pixel at (0, 0)).
struct PerspectiveCamera {
  std::string name;                              ///< may be empty
  cv::Size image_size;                           ///< may be 0 x 0 when unknown
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  ///< [[fx, s, cx], [0, fy, cy], [0, 0, 1]]
  std::vector<double> dist_coeffs;               ///< 0 (none), 4, 5, 8, 12 or 14 numbers
  cv::Matx33d rotation = cv::Matx33d::eye();     ///< world -> camera, orthonormal, det +1
  cv::Vec3d translation_m{0, 0, 0};              ///< world -> camera

  /// Throws std::invalid_argument whose message starts with the bad field's name: camera_matrix
  /// (not [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0, or not finite), dist_coeffs (count
  /// or not finite), rotation (not orthonormal to 1e-6 in every entry of R^T R - I, det not +1, not
  /// finite), translation_m (not finite), image_size (negative, or one side 0).
  void validate() const;

  /// The footage pixel of a world point; throws std::invalid_argument for a point behind the
  /// camera (Z_c <= 0).
  cv::Point2d project(const cv::Point3d& world_m) const;
  /// project() and, when d_pixel_d_world is not null, d(pixel)/d(world point) [px/m]: OpenCV's
  /// exact d(pixel)/d(X_c) (projectPoints' dpdt) times R.
  cv::Point2d project(const cv::Point3d& world_m, cv::Matx23d* d_pixel_d_world) const;
  /// The camera centre in the world, -R^T t.
  cv::Point3d centre_m() const;
  /// Z_c, the depth of a world point along the optical axis (negative behind the camera).
  double depth_m(const cv::Point3d& world_m) const;
  /// Where the ray through a footage pixel (undistorted first, iterated to 1e-12 px like LensModel)
  /// meets the world plane z = plane_z_m. Throws std::invalid_argument when the ray is parallel to
  /// the plane (|cos| < 1e-12 between ray and plane) or meets it behind the camera.
  cv::Point3d ray_meets_plane_z(cv::Point2d pixel, double plane_z_m = 0.0) const;
  /// Local scale at a world point [px/m]: the mean of |J e1| and |J e2|, J = d(pixel)/d(world) and
  /// e1, e2 the camera's x and y axes in the world (small displacements parallel to the image
  /// plane). Without distortion and skew that is (fx + fy) / (2 Z_c); it includes the distortion's
  /// local magnification. Throws like project() behind the camera.
  double pixels_per_metre(const cv::Point3d& world_m) const;

  /// World -> camera coordinates, R X_w + t.
  cv::Vec3d to_camera(const cv::Point3d& world_m) const;
};

/// Field by field, exactly (for read(write(c)) == c).
bool operator==(const PerspectiveCamera& a, const PerspectiveCamera& b);
inline bool operator!=(const PerspectiveCamera& a, const PerspectiveCamera& b) { return !(a == b); }

}  // namespace flexid::tracker
