// The fit's camera observation (apps/camera_observation.h) over the tracker's perspective camera:
// its prediction is the camera's projection, its Jacobian the central differences of it, its unit
// the metres per pixel at the reference point, and it reads the track's pixels only.
#include "camera_observation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace flexid::app {
namespace {

tracker::PerspectiveCamera oblique_camera() {
  tracker::PerspectiveCamera c;
  c.camera_matrix = cv::Matx33d(1250, 0, 320, 0, 1250, 240, 0, 0, 1);
  c.dist_coeffs = {-0.12, 0.05, 1e-3, -5e-4, 0.0};
  c.rotation = cv::Matx33d(0.819152044289, 0.0, -0.573576436351, 0.119253246695, -0.978147600734, 0.170311286565,
                           -0.561042415054, -0.207911690818, -0.801251606757);
  c.translation_m = cv::Vec3d(-0.140887351404, -0.226292620948, 1.102676209118);
  return c;
}

TEST(CameraObservation, PredictsTheProjectionWithItsJacobian) {
  const tracker::PerspectiveCamera cam = oblique_camera();
  const Eigen::Vector3d ref(0.29, -0.25, 0.1);
  const auto obs = camera_observation(cam, ref);
  EXPECT_EQ(obs->name(), "camera");
  EXPECT_EQ(obs->dimensions(), 2);
  EXPECT_NEAR(obs->metres_per_unit(), 1.0 / cam.pixels_per_metre({0.29, -0.25, 0.1}), 1e-15);
  const Eigen::Vector3d p(0.28, -0.26, 0.102);
  Eigen::Matrix3d J;
  const Eigen::Vector3d uv = obs->predict(p, &J);
  const cv::Point2d expected = cam.project({p.x(), p.y(), p.z()});
  EXPECT_EQ(uv.x(), expected.x);
  EXPECT_EQ(uv.y(), expected.y);
  // Central differences, step 1e-6 m: truncation ~ (1e-6)^2 of second derivatives ~1e4 px/m^2, noise
  // ~1e-13 px / 1e-6 m; columns of ~1e3 px/m agree to 1e-5 px/m.
  const double h = 1e-6;
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(c);
    const Eigen::Vector3d fd = (obs->predict(p + d, nullptr) - obs->predict(p - d, nullptr)) / (2 * h);
    EXPECT_NEAR(J(0, c), fd.x(), 1e-5) << c;
    EXPECT_NEAR(J(1, c), fd.y(), 1e-5) << c;
  }
}

TEST(CameraObservation, ReadsThePixelsOfTheTrack) {
  const auto obs = camera_observation(oblique_camera(), Eigen::Vector3d(0.29, -0.25, 0.1));
  identify::MeasuredPath m;
  m.t_s = {0.0, 0.01};
  m.x_m = {NAN, NAN};
  m.y_m = {NAN, NAN};
  EXPECT_THROW(obs->check(m), std::invalid_argument);
  m.u_px = {100.5, 101.0};
  m.v_px = {200.25, 199.0};
  EXPECT_NO_THROW(obs->check(m));
  EXPECT_EQ(obs->measured(m, 1), Eigen::Vector3d(101.0, 199.0, 0.0));
}

}  // namespace
}  // namespace flexid::app
