#include "flexid/tracker/perspective_camera.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace flexid::tracker {

namespace {

bool finite(const cv::Matx33d& m) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(m.val[i])) return false;
  return true;
}

// OpenCV's projection of a camera-frame point and, when `d` is given, d(pixel)/d(X_c).
cv::Point2d project_camera(const PerspectiveCamera& c, const cv::Vec3d& xc, cv::Matx23d* d) {
  const std::vector<cv::Point3d> in{{xc[0], xc[1], xc[2]}};
  std::vector<cv::Point2d> out;
  const cv::Vec3d zero(0, 0, 0);
  if (!d) {
    cv::projectPoints(in, zero, zero, c.camera_matrix, c.dist_coeffs, out);
    return out[0];
  }
  // Columns: rvec (3), tvec (3), fx fy, cx cy, distortion. With tvec = 0 the object point is X_c,
  // and d(pixel)/d(tvec) = d(pixel)/d(X_c).
  cv::Mat jac;
  cv::projectPoints(in, zero, zero, c.camera_matrix, c.dist_coeffs, out, jac);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) (*d)(i, j) = jac.at<double>(i, 3 + j);
  return out[0];
}

}  // namespace

void PerspectiveCamera::validate() const {
  const cv::Matx33d& k = camera_matrix;
  if (!finite(k) || !(k(0, 0) > 0 && k(1, 1) > 0) || k(2, 2) != 1.0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0)
    throw std::invalid_argument("camera_matrix must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0 (finite)");
  if (k(0, 1) != 0)
    throw std::invalid_argument("camera_matrix must have no skew (row 1, column 2 zero): OpenCV's projection ignores it");
  const size_t n = dist_coeffs.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    throw std::invalid_argument("dist_coeffs must have 0, 4, 5, 8, 12 or 14 numbers (OpenCV's k1 k2 p1 p2 [k3 ...]), not " +
                                std::to_string(n));
  for (double x : dist_coeffs)
    if (!std::isfinite(x)) throw std::invalid_argument("dist_coeffs must be finite");
  if (!finite(rotation)) throw std::invalid_argument("rotation must be finite");
  const cv::Matx33d e = rotation.t() * rotation - cv::Matx33d::eye();
  double worst = 0;
  for (int i = 0; i < 9; ++i) worst = std::max(worst, std::abs(e.val[i]));
  if (worst > 1e-6)
    throw std::invalid_argument("rotation must be orthonormal (R^T R = I to 1e-6; it is off by " + std::to_string(worst) + ")");
  if (cv::determinant(rotation) < 0) throw std::invalid_argument("rotation must have determinant +1 (a rotation, not a reflection)");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(translation_m[i])) throw std::invalid_argument("translation_m must be finite");
  if (image_size.width < 0 || image_size.height < 0 || (image_size.width == 0) != (image_size.height == 0))
    throw std::invalid_argument("image_size must be positive, or 0 x 0 when unknown");
}

cv::Vec3d PerspectiveCamera::to_camera(const cv::Point3d& w) const { return rotation * cv::Vec3d(w.x, w.y, w.z) + translation_m; }

double PerspectiveCamera::depth_m(const cv::Point3d& w) const { return to_camera(w)[2]; }

cv::Point3d PerspectiveCamera::centre_m() const {
  const cv::Vec3d c = -(rotation.t() * translation_m);
  return {c[0], c[1], c[2]};
}

cv::Point2d PerspectiveCamera::project(const cv::Point3d& w) const { return project(w, nullptr); }

cv::Point2d PerspectiveCamera::project(const cv::Point3d& w, cv::Matx23d* d_pixel_d_world) const {
  const cv::Vec3d xc = to_camera(w);
  if (!(xc[2] > 0))
    throw std::invalid_argument("the world point (" + std::to_string(w.x) + ", " + std::to_string(w.y) + ", " + std::to_string(w.z) +
                                ") m is behind camera '" + name + "' (depth " + std::to_string(xc[2]) + " m)");
  if (!d_pixel_d_world) return project_camera(*this, xc, nullptr);
  cv::Matx23d dc;
  const cv::Point2d p = project_camera(*this, xc, &dc);
  *d_pixel_d_world = dc * rotation;
  return p;
}

cv::Point3d PerspectiveCamera::ray_meets_plane_z(cv::Point2d pixel, double plane_z_m) const {
  // Normalised image coordinates (x/z, y/z) of the ray: OpenCV's fixed-point undistortion as the
  // start, then Newton on projectPoints (its exact Jacobian) until the reprojection is within 1e-12 px.
  std::vector<cv::Point2d> in{pixel}, out;
  cv::undistortPoints(in, out, camera_matrix, dist_coeffs, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  cv::Vec2d xn(out[0].x, out[0].y);
  for (int it = 0; it < 20; ++it) {
    cv::Matx23d d;
    const cv::Point2d p = project_camera(*this, {xn[0], xn[1], 1.0}, &d);
    const cv::Vec2d r(p.x - pixel.x, p.y - pixel.y);
    if (std::hypot(r[0], r[1]) < 1e-12) break;
    const cv::Matx22d j(d(0, 0), d(0, 1), d(1, 0), d(1, 1));  // z = 1: d/d(x/z) = d/dx
    xn -= j.inv() * r;
  }
  if (!std::isfinite(xn[0]) || !std::isfinite(xn[1]))
    throw std::invalid_argument("the pixel (" + std::to_string(pixel.x) + ", " + std::to_string(pixel.y) +
                                ") cannot be undistorted by camera '" + name + "'");
  const cv::Vec3d dir = rotation.t() * cv::Vec3d(xn[0], xn[1], 1.0);
  const cv::Point3d c = centre_m();
  if (std::abs(dir[2]) < 1e-12 * cv::norm(dir))
    throw std::invalid_argument("the ray through pixel (" + std::to_string(pixel.x) + ", " + std::to_string(pixel.y) +
                                ") is parallel to the plane z = " + std::to_string(plane_z_m) + " m");
  const double s = (plane_z_m - c.z) / dir[2];
  if (!(s > 0))
    throw std::invalid_argument("the ray through pixel (" + std::to_string(pixel.x) + ", " + std::to_string(pixel.y) +
                                ") meets the plane z = " + std::to_string(plane_z_m) + " m behind camera '" + name + "'");
  return {c.x + s * dir[0], c.y + s * dir[1], plane_z_m};
}

double PerspectiveCamera::pixels_per_metre(const cv::Point3d& w) const {
  cv::Matx23d j;
  project(w, &j);
  // The camera's x and y axes in the world are R's first two rows.
  const cv::Vec3d e1(rotation(0, 0), rotation(0, 1), rotation(0, 2)), e2(rotation(1, 0), rotation(1, 1), rotation(1, 2));
  return 0.5 * (cv::norm(j * e1) + cv::norm(j * e2));
}

bool operator==(const PerspectiveCamera& a, const PerspectiveCamera& b) {
  return a.name == b.name && a.image_size == b.image_size && a.camera_matrix == b.camera_matrix && a.dist_coeffs == b.dist_coeffs &&
         a.rotation == b.rotation && a.translation_m == b.translation_m;
}

}  // namespace flexid::tracker
