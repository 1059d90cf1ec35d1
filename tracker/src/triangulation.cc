#include "flexid/tracker/triangulation.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace flexid::tracker {

namespace {

cv::Point2d normalised(const PerspectiveCamera& c, cv::Point2d px) {
  std::vector<cv::Point2d> in{px}, out;
  cv::undistortPoints(in, out, c.camera_matrix, c.dist_coeffs, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  return out[0];
}

cv::Matx34d projection(const PerspectiveCamera& c) {
  const cv::Matx33d& r = c.rotation;
  const cv::Vec3d& t = c.translation_m;
  return {r(0, 0), r(0, 1), r(0, 2), t[0], r(1, 0), r(1, 1), r(1, 2), t[1], r(2, 0), r(2, 1), r(2, 2), t[2]};
}

// The linear (DLT) point from the normalised image coordinates.
cv::Point3d linear_point(const PerspectiveCamera& c1, const PerspectiveCamera& c2, cv::Point2d px1, cv::Point2d px2) {
  const std::vector<cv::Point2d> a{normalised(c1, px1)}, b{normalised(c2, px2)};
  cv::Mat h;
  cv::triangulatePoints(projection(c1), projection(c2), a, b, h);
  h.convertTo(h, CV_64F);
  const double w = h.at<double>(3);
  const cv::Point3d x(h.at<double>(0) / w, h.at<double>(1) / w, h.at<double>(2) / w);
  if (!(std::abs(w) > 1e-12 * cv::norm(h)) || !std::isfinite(x.x + x.y + x.z))
    throw std::invalid_argument("the two cameras' rays are parallel: no point to triangulate");
  return x;
}

void check_in_front(const PerspectiveCamera& c, const cv::Point3d& x, const char* which) {
  if (!(c.depth_m(x) > 0))
    throw std::invalid_argument(std::string("the triangulated point lies behind ") + which + " (the two pixels are not one point)");
}

// The residuals project_k(X) - px_k and their Jacobian, rows (u1, v1, u2, v2).
double residuals(const PerspectiveCamera& c1, const PerspectiveCamera& c2, cv::Point2d px1, cv::Point2d px2, const cv::Point3d& x,
                 cv::Vec4d* r, cv::Matx43d* j) {
  cv::Matx23d j1, j2;
  const cv::Point2d p1 = c1.project(x, &j1), p2 = c2.project(x, &j2);
  *r = {p1.x - px1.x, p1.y - px1.y, p2.x - px2.x, p2.y - px2.y};
  for (int k = 0; k < 3; ++k) (*j)(0, k) = j1(0, k), (*j)(1, k) = j1(1, k), (*j)(2, k) = j2(0, k), (*j)(3, k) = j2(1, k);
  return r->dot(*r);
}

}  // namespace

Triangulation triangulate(const PerspectiveCamera& c1, const PerspectiveCamera& c2, cv::Point2d px1, cv::Point2d px2) {
  Triangulation out;
  cv::Point3d x = linear_point(c1, c2, px1, px2);
  check_in_front(c1, x, "camera 1");
  check_in_front(c2, x, "camera 2");
  cv::Vec4d r;
  cv::Matx43d j;
  double cost = residuals(c1, c2, px1, px2, x, &r, &j);
  for (; out.iterations < 20; ++out.iterations) {
    const cv::Matx33d n = j.t() * j;
    if (!(std::abs(cv::determinant(n)) > 0)) throw std::invalid_argument("the two cameras' rays are parallel: no point to triangulate");
    const cv::Vec3d step = -(n.inv() * (j.t() * r));
    const cv::Point3d next = x + cv::Point3d(step[0], step[1], step[2]);
    if (!(c1.depth_m(next) > 0 && c2.depth_m(next) > 0)) break;
    cv::Vec4d rn;
    cv::Matx43d jn;
    const double cn = residuals(c1, c2, px1, px2, next, &rn, &jn);
    if (!(cn <= cost)) break;  // the minimum to rounding
    x = next, r = rn, j = jn, cost = cn;
    if (cv::norm(step) < 1e-12) break;
  }
  out.world_m = x;
  out.reprojection_rms_px = std::sqrt(cost / 4.0);
  return out;
}

}  // namespace flexid::tracker
