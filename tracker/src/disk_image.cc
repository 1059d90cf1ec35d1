#include "flexid/tracker/disk_image.h"

#include <cmath>
#include <stdexcept>

namespace flexid::tracker {

cv::Point2d disk_image_offset(const PerspectiveCamera& camera, const Disk& disk, int samples) {
  if (!(disk.radius_m > 0 && std::isfinite(disk.radius_m))) throw std::invalid_argument("the disk's radius must be a positive number of metres");
  if (samples < 8) throw std::invalid_argument("the disk's rim needs at least 8 samples");
  const double nn = cv::norm(disk.normal);
  if (!(nn > 0 && std::isfinite(nn))) throw std::invalid_argument("the disk's normal must be a non-zero vector");
  const cv::Vec3d n = disk.normal / nn;
  // Two unit vectors spanning the disk's plane.
  const cv::Vec3d seed = std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0);
  const cv::Vec3d e1 = cv::normalize(seed - seed.dot(n) * n), e2 = n.cross(e1);
  std::vector<cv::Point2d> rim;
  for (int k = 0; k < samples; ++k) {
    const double a = 2.0 * M_PI * k / samples;
    const cv::Vec3d p = cv::Vec3d(disk.centre_m.x, disk.centre_m.y, disk.centre_m.z) + disk.radius_m * (std::cos(a) * e1 + std::sin(a) * e2);
    rim.push_back(camera.project(cv::Point3d(p[0], p[1], p[2])));
  }
  // The polygon's area centroid, about its first vertex (for rounding).
  const cv::Point2d o = rim[0];
  double area2 = 0, cx = 0, cy = 0;
  for (int k = 0; k < samples; ++k) {
    const cv::Point2d a = rim[static_cast<size_t>(k)] - o, b = rim[static_cast<size_t>((k + 1) % samples)] - o;
    const double c = a.x * b.y - b.x * a.y;
    area2 += c, cx += (a.x + b.x) * c, cy += (a.y + b.y) * c;
  }
  if (!(std::abs(area2) > 0)) throw std::invalid_argument("the disk is seen edge-on: its image has no area");
  const cv::Point2d centroid = o + cv::Point2d(cx / (3.0 * area2), cy / (3.0 * area2));
  return centroid - camera.project(disk.centre_m);
}

}  // namespace flexid::tracker
