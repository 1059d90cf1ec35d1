// The perspective camera against references that are not its code: projections computed by hand,
// OpenCV's projectPoints called directly, central differences, and ray/plane intersections derived
// by hand for a tilted camera.
#include "flexid/tracker/perspective_camera.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "flexid/tracker/camera_model.h"

namespace flexid::tracker {
namespace {

// interface.md's example camera: looking down world -z from 1.5 m, image v along world -y.
PerspectiveCamera example_camera() {
  PerspectiveCamera c;
  c.name = "left";
  c.image_size = {1280, 800};
  c.camera_matrix = {1800.0, 0.0, 640.0, 0.0, 1800.0, 400.0, 0.0, 0.0, 1.0};
  c.dist_coeffs = {0, 0, 0, 0, 0};
  c.rotation = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  c.translation_m = {-0.2, -0.1, 1.5};
  return c;
}

// A camera at C = (0, -1, 1) looking at the world origin, 45 degrees down onto the plane z = 0:
// camera x = world x, camera z (optical axis) = (0, 1, -1)/sqrt 2, camera y = z x x = (0, -1, -1)/sqrt 2;
// R's rows are those axes and t = -R C = (0, 0, sqrt 2).
PerspectiveCamera tilted_camera(std::vector<double> dist = {}) {
  PerspectiveCamera c;
  const double h = std::sqrt(0.5);
  c.camera_matrix = {1000.0, 0.0, 320.0, 0.0, 1100.0, 240.0, 0.0, 0.0, 1.0};
  c.dist_coeffs = std::move(dist);
  c.rotation = {1, 0, 0, 0, -h, -h, 0, h, -h};
  c.translation_m = {0.0, 0.0, std::sqrt(2.0)};
  return c;
}

// A general pose: rotation from a Rodrigues vector, the camera 0.9 m from the points.
PerspectiveCamera general_camera(std::vector<double> dist) {
  PerspectiveCamera c;
  c.camera_matrix = {1500.0, 0.0, 650.5, 0.0, 1480.0, 390.25, 0.0, 0.0, 1.0};
  c.dist_coeffs = std::move(dist);
  cv::Rodrigues(cv::Vec3d(2.9, 0.25, -0.2), c.rotation);
  c.translation_m = {-0.12, 0.05, 0.9};
  return c;
}

const std::vector<std::vector<double>> kDistortions = {
    {},
    {-0.21, 0.08, 4e-4, -3e-4},
    {-0.21, 0.08, 4e-4, -3e-4, -0.02},
    {-0.21, 0.08, 4e-4, -3e-4, -0.02, 0.01, -0.005, 0.002},
    {-0.21, 0.08, 4e-4, -3e-4, -0.02, 0.01, -0.005, 0.002, 1e-3, -2e-4, 5e-4, 1e-4},
    {-0.21, 0.08, 4e-4, -3e-4, -0.02, 0.01, -0.005, 0.002, 1e-3, -2e-4, 5e-4, 1e-4, 0.01, -0.008},
};

// Hand computation: X_c = R X_w + t = (0.1 - 0.2, -0.05 - 0.1, 0 + 1.5) = (-0.1, -0.15, 1.5);
// u = 640 + 1800 (-0.1 / 1.5) = 520, v = 400 + 1800 (-0.15 / 1.5) = 220. Tolerance 1e-9 px: rounding.
TEST(PerspectiveCamera, ProjectsAsAHandComputedPinhole) {
  const PerspectiveCamera c = example_camera();
  c.validate();
  const cv::Point2d p = c.project({0.1, 0.05, 0.0});
  EXPECT_NEAR(p.x, 520.0, 1e-9);
  EXPECT_NEAR(p.y, 220.0, 1e-9);
  EXPECT_NEAR(c.depth_m({0.1, 0.05, 0.0}), 1.5, 1e-15);
  EXPECT_NEAR(c.depth_m({0.1, 0.05, 0.25}), 1.25, 1e-15);
  // The centre: -R^T t = -(−0.2, 0.1, −1.5) = (0.2, -0.1, 1.5).
  const cv::Point3d centre = c.centre_m();
  EXPECT_NEAR(centre.x, 0.2, 1e-15);
  EXPECT_NEAR(centre.y, -0.1, 1e-15);
  EXPECT_NEAR(centre.z, 1.5, 1e-15);
  // fx / Z = 1800 / 1.5 px per metre parallel to the image plane.
  EXPECT_NEAR(c.pixels_per_metre({0.1, 0.05, 0.0}), 1200.0, 1e-9);
  // With fx != fy, (fx + fy) / (2 Z): the mean of the two axes' scales.
  PerspectiveCamera d = c;
  d.camera_matrix(1, 1) = 1700.0;
  EXPECT_NEAR(d.pixels_per_metre({0.1, 0.05, 0.0}), 3500.0 / 3.0, 1e-9);
}

// OpenCV's projectPoints, called with the Rodrigues vector of R and t on the world points, is the
// reference for every distortion model (4 to 14 coefficients). 1e-9 px: both are the same
// arithmetic, in a different order.
TEST(PerspectiveCamera, ProjectionIsOpenCvsProjectPoints) {
  for (const auto& dist : kDistortions) {
    const PerspectiveCamera c = general_camera(dist);
    c.validate();
    cv::Vec3d rvec;
    cv::Rodrigues(c.rotation, rvec);
    std::vector<cv::Point3d> world;
    for (double x : {-0.15, 0.0, 0.07, 0.2})
      for (double y : {-0.1, 0.0, 0.12}) world.emplace_back(x, y, 0.3 * x * y);
    std::vector<cv::Point2d> ref;
    cv::projectPoints(world, rvec, c.translation_m, c.camera_matrix, dist, ref);
    for (size_t i = 0; i < world.size(); ++i) {
      const cv::Point2d p = c.project(world[i]);
      EXPECT_NEAR(p.x, ref[i].x, 1e-9) << dist.size() << " coefficients, point " << i;
      EXPECT_NEAR(p.y, ref[i].y, 1e-9) << dist.size() << " coefficients, point " << i;
    }
  }
}

// The 2 x 3 Jacobian against central differences of project(), step h = 1e-5 m. The truncation
// error is ~h^2/6 |p'''| ~ 1e-10 * f / Z^3 ~ 1e-6 px/m here and rounding ~1e-13 px / h = 1e-8
// px/m, against entries of ~1700 px/m: tolerance 1e-4 px/m (6e-8 relative).
TEST(PerspectiveCamera, JacobianMatchesCentralDifferences) {
  const double h = 1e-5;
  double worst = 0.0;
  for (const auto& dist : kDistortions) {
    const PerspectiveCamera c = general_camera(dist);
    for (const cv::Point3d w : {cv::Point3d(0.0, 0.0, 0.0), cv::Point3d(0.18, -0.09, 0.02), cv::Point3d(-0.12, 0.11, -0.05)}) {
      cv::Matx23d j;
      const cv::Point2d p = c.project(w, &j);
      EXPECT_NEAR(cv::norm(p - c.project(w)), 0.0, 1e-12);
      for (int k = 0; k < 3; ++k) {
        cv::Point3d a = w, b = w;
        (k == 0 ? a.x : k == 1 ? a.y : a.z) += h;
        (k == 0 ? b.x : k == 1 ? b.y : b.z) -= h;
        const cv::Point2d d = (c.project(a) - c.project(b)) * (1.0 / (2 * h));
        EXPECT_NEAR(j(0, k), d.x, 1e-4) << dist.size() << " coefficients, column " << k;
        EXPECT_NEAR(j(1, k), d.y, 1e-4) << dist.size() << " coefficients, column " << k;
        worst = std::max({worst, std::abs(j(0, k) - d.x), std::abs(j(1, k) - d.y)});
      }
    }
  }
  std::printf("Jacobian vs central differences: worst %.2e px/m\n", worst);
}

// pixels_per_metre is the mean scale of small displacements along the camera's x and y axes:
// checked against central differences of project() along those axes (h = 1e-6 m; same bounds as
// above, tolerance 1e-4 px/m), with distortion that changes it by several per cent.
TEST(PerspectiveCamera, PixelsPerMetreIsTheLocalScaleAlongTheImagePlane) {
  const PerspectiveCamera c = general_camera(kDistortions[2]);
  const PerspectiveCamera ideal = general_camera({});
  const double h = 1e-6;
  for (const cv::Point3d w : {cv::Point3d(0.0, 0.0, 0.0), cv::Point3d(0.2, -0.12, 0.0)}) {
    double s = 0;
    for (int axis = 0; axis < 2; ++axis) {
      const cv::Point3d e(c.rotation(axis, 0), c.rotation(axis, 1), c.rotation(axis, 2));
      s += 0.5 * cv::norm(c.project(w + h * e) - c.project(w - h * e)) / (2 * h);
    }
    EXPECT_NEAR(c.pixels_per_metre(w), s, 1e-4);
    // Without distortion: (fx + fy) / (2 Z_c).
    EXPECT_NEAR(ideal.pixels_per_metre(w), (1500.0 + 1480.0) / (2 * ideal.depth_m(w)), 1e-9);
  }
  const cv::Point3d corner(0.2, -0.12, 0.0);
  EXPECT_GT(std::abs(c.pixels_per_metre(corner) / ideal.pixels_per_metre(corner) - 1.0), 0.02);  // distortion mattered
}

// For the 45-degree camera, the ray through pixel (cx + fx b, cy + fy a) has the world direction
// b x_c + a y_c + z_c = (b, (1 - a)/sqrt 2, (-1 - a)/sqrt 2) from C = (0, -1, 1); it meets z = z0 at
// s = sqrt 2 (1 - z0) / (1 + a): x = sqrt 2 b (1 - z0)/(1 + a), y = -1 + (1 - a)(1 - z0)/(1 + a).
// Tolerance 1e-12 m: rounding of the undistortion (no distortion: exact) and the intersection.
TEST(PerspectiveCamera, RayMeetsPlaneOfATiltedCameraAsDerivedByHand) {
  const PerspectiveCamera c = tilted_camera();
  c.validate();
  const cv::Point3d centre = c.centre_m();
  EXPECT_NEAR(centre.x, 0.0, 1e-15);
  EXPECT_NEAR(centre.y, -1.0, 1e-15);
  EXPECT_NEAR(centre.z, 1.0, 1e-15);
  for (double a : {-0.3, 0.0, 0.1, 0.25})
    for (double b : {-0.2, 0.0, 0.15})
      for (double z0 : {0.0, 0.4, -0.2}) {
        const cv::Point2d px(320.0 + 1000.0 * b, 240.0 + 1100.0 * a);
        const cv::Point3d w = c.ray_meets_plane_z(px, z0);
        EXPECT_NEAR(w.x, std::sqrt(2.0) * b * (1 - z0) / (1 + a), 1e-12) << a << " " << b << " " << z0;
        EXPECT_NEAR(w.y, -1.0 + (1 - a) * (1 - z0) / (1 + a), 1e-12) << a << " " << b << " " << z0;
        EXPECT_EQ(w.z, z0);
      }
  // The principal point's ray meets z = 0 at the origin, the point the camera looks at.
  const cv::Point3d o = c.ray_meets_plane_z({320.0, 240.0});
  EXPECT_NEAR(cv::norm(o), 0.0, 1e-12);
}

// world -> pixel -> world through every distortion model, on planes z = 0 and z = 0.04:
// 1e-9 m (the ray is undistorted to 1e-12 px, ~1e-15 m at ~1700 px/m; the bound leaves room for
// the intersection's rounding only). Distortion moves the points by tens of pixels (checked).
TEST(PerspectiveCamera, RoundTripThroughDistortionToNanometres) {
  double worst = 0.0, moved = 0.0;
  for (const auto& dist : kDistortions) {
    const PerspectiveCamera c = general_camera(dist), ideal = general_camera({});
    for (double z : {0.0, 0.04})
      for (double x : {-0.2, -0.05, 0.0, 0.11, 0.22})
        for (double y : {-0.14, 0.0, 0.09, 0.15}) {
          const cv::Point3d w(x, y, z);
          const cv::Point3d back = c.ray_meets_plane_z(c.project(w), z);
          worst = std::max(worst, cv::norm(back - w));
          EXPECT_NEAR(back.x, x, 1e-9) << dist.size() << " coefficients";
          EXPECT_NEAR(back.y, y, 1e-9) << dist.size() << " coefficients";
          moved = std::max(moved, cv::norm(c.project(w) - ideal.project(w)));
        }
  }
  std::printf("round trip world -> pixel -> world: worst %.2e m; distortion moves points up to %.1f px\n", worst, moved);
  EXPECT_GT(moved, 10.0);
}

// A point behind the camera, a ray parallel to the plane and a plane behind the camera are errors.
// In the tilted camera a pixel at normalised y = a has the world direction's z = -(1 + a)/sqrt 2:
// a = -1 is parallel to z = 0, a = -2 rises away from it (the plane is met behind the camera).
TEST(PerspectiveCamera, BehindTheCameraAndParallelRaysAreErrors) {
  const PerspectiveCamera c = example_camera();
  EXPECT_THROW(c.project({0.0, 0.0, 2.0}), std::invalid_argument);    // Z_c = -0.5
  EXPECT_THROW(c.project({0.0, 0.0, 1.5}), std::invalid_argument);    // Z_c = 0
  cv::Matx23d j;
  EXPECT_THROW(c.project({0.1, 0.1, 3.0}, &j), std::invalid_argument);
  EXPECT_THROW(c.pixels_per_metre({0.0, 0.0, 2.0}), std::invalid_argument);
  EXPECT_LT(c.depth_m({0.0, 0.0, 2.0}), 0.0);
  const PerspectiveCamera t = tilted_camera();
  EXPECT_THROW(t.ray_meets_plane_z({320.0, 240.0 - 1100.0}), std::invalid_argument);
  EXPECT_THROW(t.ray_meets_plane_z({320.0, 240.0 - 2200.0}), std::invalid_argument);
  EXPECT_THROW(c.ray_meets_plane_z({600.0, 380.0}, 1.6), std::invalid_argument);  // the plane above the camera
  try {
    c.project({0.0, 0.0, 2.0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("behind camera 'left'"), std::string::npos) << e.what();
  }
}

std::string validate_message(const PerspectiveCamera& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PerspectiveCamera, ValidateNamesTheBadField) {
  const PerspectiveCamera good = example_camera();
  EXPECT_EQ(validate_message(good), "");
  const auto starts = [](const std::string& s, const std::string& field) { return s.rfind(field, 0) == 0; };
  PerspectiveCamera c = good;
  c.rotation(0, 0) = 1.0 + 2e-6;  // R^T R off by 4e-6
  EXPECT_TRUE(starts(validate_message(c), "rotation")) << validate_message(c);
  c.rotation(0, 0) = 1.0 + 4e-7;  // off by 8e-7: accepted (1e-6)
  EXPECT_EQ(validate_message(c), "");
  c = good;
  c.rotation = {1, 0, 0, 0, 1, 0, 0, 0, -1};  // a reflection
  EXPECT_TRUE(starts(validate_message(c), "rotation")) << validate_message(c);
  c = good;
  c.dist_coeffs = {0.1, 0.2, 0.3};
  EXPECT_TRUE(starts(validate_message(c), "dist_coeffs")) << validate_message(c);
  c.dist_coeffs = {};
  EXPECT_EQ(validate_message(c), "");
  c.dist_coeffs = {0.1, 0.0, 0.0, std::nan("")};
  EXPECT_TRUE(starts(validate_message(c), "dist_coeffs")) << validate_message(c);
  c = good;
  c.camera_matrix(0, 0) = -1800.0;
  EXPECT_TRUE(starts(validate_message(c), "camera_matrix")) << validate_message(c);
  c = good;
  c.camera_matrix(0, 1) = 0.5;  // skew: projectPoints would ignore it
  EXPECT_TRUE(starts(validate_message(c), "camera_matrix")) << validate_message(c);
  c = good;
  c.camera_matrix(2, 2) = 0.0;  // singular
  EXPECT_TRUE(starts(validate_message(c), "camera_matrix")) << validate_message(c);
  c = good;
  c.translation_m[1] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(starts(validate_message(c), "translation_m")) << validate_message(c);
  c = good;
  c.image_size = {0, 800};
  EXPECT_TRUE(starts(validate_message(c), "image_size")) << validate_message(c);
  c.image_size = {0, 0};  // unknown
  EXPECT_EQ(validate_message(c), "");
}

// ---- CameraCalibration in its perspective form, and the planar form's new functions.

TEST(CameraCalibration, PerspectiveFormIsCameraOnesRayOnZeroAndItsProjection) {
  CameraCalibration cal;
  EXPECT_FALSE(cal.is_perspective());
  cal.cameras.push_back(tilted_camera());
  EXPECT_TRUE(cal.is_perspective());
  cal.validate();
  // The hand-derived intersection above at z0 = 0, a = 0.1, b = -0.2.
  const cv::Point2d w = cal.image_to_world({320.0 - 200.0, 240.0 + 110.0});
  EXPECT_NEAR(w.x, std::sqrt(2.0) * -0.2 / 1.1, 1e-12);
  EXPECT_NEAR(w.y, -1.0 + 0.9 / 1.1, 1e-12);
  const cv::Point2d p = cal.world_to_image(w);
  EXPECT_NEAR(p.x, 120.0, 1e-9);
  EXPECT_NEAR(p.y, 350.0, 1e-9);
  const cv::Point2d p3 = cal.world_to_image(cv::Point3d(0.0, 0.0, 0.0));
  EXPECT_NEAR(p3.x, 320.0, 1e-9);
  EXPECT_NEAR(p3.y, 240.0, 1e-9);
  // The origin is sqrt 2 m from the camera on its axis: (fx + fy) / (2 sqrt 2) px/m.
  EXPECT_NEAR(cal.pixels_per_metre({0.0, 0.0, 0.0}), 2100.0 / (2 * std::sqrt(2.0)), 1e-9);
  EXPECT_THROW(cal.world_to_image(cv::Point3d(0.0, -1.0, 2.0)), std::invalid_argument);  // behind
  // Through distortion (camera 1 of a stereo pair: camera 2 plays no part here): 1e-9 m.
  cal.cameras = {general_camera(kDistortions[5]), tilted_camera()};
  cal.validate();
  for (double x : {-0.1, 0.0, 0.17})
    for (double y : {-0.08, 0.13}) {
      const cv::Point2d back = cal.image_to_world(cal.world_to_image(cv::Point2d(x, y)));
      EXPECT_NEAR(back.x, x, 1e-9);
      EXPECT_NEAR(back.y, y, 1e-9);
    }
  cal.cameras.push_back(tilted_camera());
  EXPECT_THROW(cal.validate(), std::invalid_argument);  // three cameras
}

// Planar form: world_to_image(x, y, z) ignores z (the orthographic view of the x-y plane), by hand:
// origin (100, 50), 1e-3 m/px, axis 90 deg: u = 100 - y / s, v = 50 - x / s.
TEST(CameraCalibration, PlanarFormIgnoresZAndScalesByTheLensLocally) {
  CameraCalibration cal;
  cal.planar = {{100.0, 50.0}, 1e-3, 90.0};
  cal.validate();
  const cv::Point2d p = cal.world_to_image(cv::Point3d(0.01, 0.02, 5.0));
  EXPECT_NEAR(p.x, 80.0, 1e-9);
  EXPECT_NEAR(p.y, 40.0, 1e-9);
  EXPECT_EQ(p, cal.world_to_image(cv::Point2d(0.01, 0.02)));
  EXPECT_NEAR(cal.pixels_per_metre({0.3, -0.2, 1.0}), 1000.0, 1e-9);
  // With a lens: against central differences of world_to_image along x and y (h = 1e-7 m, 2.5e-4 px
  // of step; rounding ~3e-7 px/m, truncation far less: tolerance 1e-4 px/m of ~2500).
  cal.planar = {{330.5, 120.25}, 4.0e-4, 12.0};
  cal.lens = LensModel{{800.0, 0.0, 320.0, 0.0, 805.0, 240.0, 0.0, 0.0, 1.0}, {-0.18, 0.05, 1e-3, -5e-4, 0.0}};
  cal.validate();
  const double h = 1e-7;
  for (const cv::Point2d w : {cv::Point2d(0.0, 0.0), cv::Point2d(0.09, -0.06)}) {
    const double sx = cv::norm(cal.world_to_image(w + cv::Point2d(h, 0)) - cal.world_to_image(w - cv::Point2d(h, 0))) / (2 * h);
    const double sy = cv::norm(cal.world_to_image(w + cv::Point2d(0, h)) - cal.world_to_image(w - cv::Point2d(0, h))) / (2 * h);
    EXPECT_NEAR(cal.pixels_per_metre({w.x, w.y, 0.0}), 0.5 * (sx + sy), 1e-4) << w;
  }
  EXPECT_GT(std::abs(cal.pixels_per_metre({0.09, -0.06, 0.0}) * 4.0e-4 - 1.0), 0.02);  // the lens mattered
}

}  // namespace
}  // namespace flexid::tracker
