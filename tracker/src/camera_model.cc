#include "flexid/tracker/camera_model.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace flexid::tracker {

void LensModel::validate() const {
  const size_t n = dist_coeffs.size();
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    throw std::invalid_argument("dist_coeffs must have 4, 5, 8, 12 or 14 numbers (OpenCV's k1 k2 p1 p2 [k3 ...]), not " +
                                std::to_string(n));
  for (double d : dist_coeffs)
    if (!std::isfinite(d)) throw std::invalid_argument("dist_coeffs must be finite");
  const cv::Matx33d& k = camera_matrix;
  if (!(k(0, 0) > 0 && k(1, 1) > 0) || k(2, 2) != 1.0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0)
    throw std::invalid_argument("camera_matrix must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0");
}

cv::Point2d LensModel::undistort(cv::Point2d p) const {
  std::vector<cv::Point2d> in{p}, out;
  cv::undistortPoints(in, out, camera_matrix, dist_coeffs, cv::noArray(), camera_matrix,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  return out[0];
}

cv::Point2d LensModel::distort(cv::Point2d p) const {
  const cv::Matx33d& k = camera_matrix;
  const double yn = (p.y - k(1, 2)) / k(1, 1), xn = (p.x - k(0, 2) - k(0, 1) * yn) / k(0, 0);
  std::vector<cv::Point3d> in{{xn, yn, 1.0}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix, dist_coeffs, out);
  return out[0];
}

void CameraCalibration::validate() const {
  if (is_perspective()) {
    if (cameras.size() > 2) throw std::invalid_argument("cameras must hold 1 or 2 cameras, not " + std::to_string(cameras.size()));
    for (const PerspectiveCamera& c : cameras) c.validate();
  } else {
    planar.validate();
    if (lens) lens->validate();
  }
  if (reprojection_rms_px && !(std::isfinite(*reprojection_rms_px) && *reprojection_rms_px >= 0))
    throw std::invalid_argument("reprojection_rms_px must be a number >= 0");
}

cv::Point2d CameraCalibration::image_to_world(cv::Point2d uv) const {
  if (is_perspective()) {
    const cv::Point3d w = cameras.front().ray_meets_plane_z(uv, 0.0);
    return {w.x, w.y};
  }
  return planar.pixel_to_world(lens ? lens->undistort(uv) : uv);
}

cv::Point2d CameraCalibration::world_to_image(cv::Point2d xy) const { return world_to_image(cv::Point3d(xy.x, xy.y, 0.0)); }

cv::Point2d CameraCalibration::world_to_image(const cv::Point3d& w) const {
  if (is_perspective()) return cameras.front().project(w);
  const cv::Point2d ideal = planar.world_to_pixel({w.x, w.y});
  return lens ? lens->distort(ideal) : ideal;
}

double CameraCalibration::pixels_per_metre(const cv::Point3d& w) const {
  if (is_perspective()) return cameras.front().pixels_per_metre(w);
  const double s = 1.0 / planar.metres_per_px;
  if (!lens) return s;
  // d(footage)/d(world x, y) = d(footage)/d(X_c at z = 1) * d(X_c)/d(ideal pixel) * d(ideal)/d(world).
  const LensModel& l = *lens;
  const cv::Point2d ideal = planar.world_to_pixel({w.x, w.y});
  const cv::Matx33d& k = l.camera_matrix;
  const double yn = (ideal.y - k(1, 2)) / k(1, 1), xn = (ideal.x - k(0, 2) - k(0, 1) * yn) / k(0, 0);
  std::vector<cv::Point2d> out;
  cv::Mat jac;
  cv::projectPoints(std::vector<cv::Point3d>{{xn, yn, 1.0}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, l.dist_coeffs, out, jac);
  const cv::Matx22d d_footage_d_n(jac.at<double>(0, 3), jac.at<double>(0, 4), jac.at<double>(1, 3), jac.at<double>(1, 4));
  const cv::Matx22d d_n_d_ideal(1.0 / k(0, 0), -k(0, 1) / (k(0, 0) * k(1, 1)), 0.0, 1.0 / k(1, 1));
  const double a = planar.x_axis_deg * M_PI / 180.0, c = std::cos(a), sn = std::sin(a);
  const cv::Matx22d d_ideal_d_world(c * s, -sn * s, -sn * s, -c * s);
  const cv::Matx22d j = d_footage_d_n * d_n_d_ideal * d_ideal_d_world;
  return 0.5 * (std::hypot(j(0, 0), j(1, 0)) + std::hypot(j(0, 1), j(1, 1)));
}

bool operator==(const LensModel& a, const LensModel& b) {
  return a.camera_matrix == b.camera_matrix && a.dist_coeffs == b.dist_coeffs;
}

bool operator==(const PlanarCalibration& a, const PlanarCalibration& b) {
  return a.origin_px == b.origin_px && a.metres_per_px == b.metres_per_px && a.x_axis_deg == b.x_axis_deg;
}

bool operator==(const CameraCalibration& a, const CameraCalibration& b) {
  return a.planar == b.planar && a.lens == b.lens && a.cameras == b.cameras && a.reprojection_rms_px == b.reprojection_rms_px;
}

}  // namespace flexid::tracker
