// Where a camera images a flat circular target: the centre of the disk's image is not the image of
// the disk's centre when the disk is seen obliquely (perspective foreshortens its far half).
#pragma once

#include <opencv2/core.hpp>

#include "flexid/tracker/perspective_camera.h"

namespace flexid::tracker {

/// A flat disk in the world: centre, unit normal (any sign) and radius.
struct Disk {
  cv::Point3d centre_m;
  cv::Vec3d normal{0, 0, 1};
  double radius_m = 0.0;
};

/// The area centroid of the disk's image in the footage (its rim sampled at `samples` points
/// through the camera model, distortion included, and the polygon's centroid taken) minus the
/// footage pixel of its centre [px]. That centroid is what an intensity centroid of a uniformly
/// bright disk measures; without distortion it is the centre of the image ellipse. The polygon's
/// error is O(1/samples^2) of the offset. Throws std::invalid_argument for radius <= 0, a zero
/// normal, fewer than 8 samples, or a rim point behind the camera.
cv::Point2d disk_image_offset(const PerspectiveCamera& camera, const Disk& disk, int samples = 256);

}  // namespace flexid::tracker
