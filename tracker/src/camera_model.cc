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

cv::Point2d CameraCalibration::image_to_world(cv::Point2d uv) const {
  return planar.pixel_to_world(lens ? lens->undistort(uv) : uv);
}

cv::Point2d CameraCalibration::world_to_image(cv::Point2d xy) const {
  const cv::Point2d ideal = planar.world_to_pixel(xy);
  return lens ? lens->distort(ideal) : ideal;
}

}  // namespace flexid::tracker
