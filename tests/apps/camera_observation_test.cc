// The fit's camera observation (apps/camera_observation.h) over the tracker's perspective camera:
// its prediction is the camera's projection, its Jacobian the central differences of it, its unit
// the metres per pixel at the reference point, and it reads the track's pixels only; a fit through
// it carries the camera's intrinsics and pose in its budget, each against whole refits.
#include "camera_observation.h"

#include <cstdio>
#include <random>
#include <string>

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "../identify/fit_test_util.h"
#include "flexid/identify/fit.h"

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

// A camera 1 m in front of the paper's beam (its plane z = 0), turned 10 degrees about its y axis,
// with barrel distortion: 1500 px focal length, about 0.7 mm per pixel.
tracker::PerspectiveCamera beam_camera() {
  tracker::PerspectiveCamera c;
  c.image_size = {1280, 1024};
  c.camera_matrix = cv::Matx33d(1500, 0, 640, 0, 1500, 512, 0, 0, 1);
  c.dist_coeffs = {-0.1, 0.02, 0.0, 0.0, 0.0};
  cv::Matx33d Q;
  cv::Rodrigues(cv::Vec3d(0, 10 * M_PI / 180, 0), Q);
  c.rotation = Q * cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  c.translation_m = -(c.rotation * cv::Vec3d(0.2 - std::sin(10 * M_PI / 180), -0.15, std::cos(10 * M_PI / 180)));
  return c;
}

// The camera with one of camera_input_tolerances' inputs moved, written here from the inputs'
// definitions (tolerances.h): fx, fy (and skew) scaled, the principal point shifted, every
// distortion coefficient scaled, the centre moved along a world axis, a turn about a camera axis.
tracker::PerspectiveCamera moved(tracker::PerspectiveCamera c, const std::string& name, double d) {
  if (name == "focal_length") {
    c.camera_matrix(0, 0) *= 1 + d;
    c.camera_matrix(0, 1) *= 1 + d;
    c.camera_matrix(1, 1) *= 1 + d;
  } else if (name == "principal_point_u_px") {
    c.camera_matrix(0, 2) += d;
  } else if (name == "distortion") {
    for (double& k : c.dist_coeffs) k *= 1 + d;
  } else if (name == "camera_position_z_m") {
    const cv::Vec3d centre = -(c.rotation.t() * c.translation_m) + cv::Vec3d(0, 0, d);
    c.translation_m = -(c.rotation * centre);
  } else if (name == "camera_angle_x_rad") {
    cv::Matx33d Q;
    cv::Rodrigues(cv::Vec3d(d, 0, 0), Q);
    const cv::Vec3d centre = -(c.rotation.t() * c.translation_m);
    c.rotation = Q * c.rotation;
    c.translation_m = -(c.rotation * centre);
  } else {
    ADD_FAILURE() << name;
  }
  return c;
}

// The paper's beam (4 elements, alpha 0.3 1/s, `seconds` at 100 fps) seen by beam_camera(), 0.05 px noise.
identify::MeasuredPath pixel_track(const ancf::BeamExperiment& truth, const tracker::PerspectiveCamera& cam,
                                   double seconds) {
  identify::MeasuredPath m = identify::testing::synthetic_track(truth, 100.0, seconds, 0.0, 0.0, 1);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (size_t k = 0; k < m.size(); ++k) {
    const cv::Point2d uv = cam.project({m.x_m[k], m.y_m[k], 0.0});
    m.u_px.push_back(uv.x + noise(rng));
    m.v_px.push_back(uv.y + noise(rng));
  }
  return m;
}

std::unique_ptr<identify::Observation> observation_of(const tracker::PerspectiveCamera& cam,
                                                      const identify::MeasuredPath& m) {
  const cv::Point3d ref = cam.ray_meets_plane_z({m.u_px[0], m.v_px[0]}, 0.0);
  return camera_observation(cam, Eigen::Vector3d(ref.x, ref.y, ref.z));
}

// Each camera input's component of E and alpha (the fitted path seen through the camera moved by
// +-1 sigma, projected on the unknowns) against half the difference of two whole refits through
// the moved cameras: 1 % plus 1e5 Pa and 2e-6 1/s (measured: within 0.05 %; the world inputs'
// test allows 5 % for inputs that move the simulation, fit_uncertainty_test.cc).
TEST(CameraObservation, CameraInputsInTheBudgetMatchWholeRefits) {
  // The sanitized build fits 1.5 s and checks one input (each fit is ~10 s there).
  const double seconds = identify::testing::sanitized() ? 1.5 : 3.0;
  ancf::BeamExperiment truth = identify::testing::paper_case(4, seconds);
  truth.structure.damping.alpha_per_s = 0.3;
  const tracker::PerspectiveCamera cam = beam_camera();
  const identify::MeasuredPath track = pixel_track(truth, cam, seconds);
  identify::FitOptions o;
  o.uncertainty.tolerances = identify::SpecTolerances::exact();
  o.uncertainty.refine_mesh = o.uncertainty.refine_step = false;
  o.function_tolerance = o.parameter_tolerance = 1e-14;
  identify::SpecTolerances& t = o.uncertainty.tolerances;
  t.focal_length = 2e-3;
  t.principal_point_px = 1.0;
  t.distortion = 0.05;
  t.camera_position_m = 1e-3;
  t.camera_angle_rad = 1e-3;
  const auto obs = observation_of(cam, track);
  const identify::FitSummary s = identify::fit(truth, track, o, obs.get());
  ASSERT_TRUE(s.trusted()) << s.brief_report();
  for (const char* name : {"focal_length", "principal_point_u_px", "principal_point_v_px", "distortion",
                           "camera_position_x_m", "camera_position_y_m", "camera_position_z_m", "camera_angle_x_rad",
                           "camera_angle_y_rad", "camera_angle_z_rad"})
    EXPECT_NE(s.uncertainty.find(name), nullptr) << name;
  identify::FitOptions refit;
  refit.uncertainty.enabled = false;
  refit.function_tolerance = refit.parameter_tolerance = 1e-14;
  const std::pair<const char*, double> checked[] = {
      {"focal_length", 2e-3}, {"camera_angle_x_rad", 1e-3}, {"distortion", 0.05}, {"camera_position_z_m", 1e-3}};
  double largest = 0.0;
  for (const auto& [name, std] : checked) {
    if (identify::testing::sanitized() && std::string(name) != "focal_length") continue;
    const identify::FitSummary p = identify::fit(truth, track, refit, observation_of(moved(cam, name, std), track).get());
    const identify::FitSummary m = identify::fit(truth, track, refit, observation_of(moved(cam, name, -std), track).get());
    const identify::UncertaintyComponent* c = s.uncertainty.find(name);
    ASSERT_NE(c, nullptr) << name;
    const double ce = c->std[s.uncertainty.index("youngs_modulus_pa")], ca = c->std[s.uncertainty.index("alpha_per_s")];
    const double de = 0.5 * (p.youngs_modulus_pa - m.youngs_modulus_pa), da = 0.5 * (p.alpha_per_s - m.alpha_per_s);
    std::printf("  %-20s E: budget %+.4e Pa, refits %+.4e Pa;  alpha: budget %+.3e, refits %+.3e 1/s\n", name, ce, de,
                ca, da);
    EXPECT_NEAR(ce, de, 0.01 * std::abs(de) + 1e5) << name;
    EXPECT_NEAR(ca, da, 0.01 * std::abs(da) + 2e-6) << name;
    largest = std::max(largest, std::abs(de));
  }
  EXPECT_GT(largest, 1e6);  // at least one sensitivity well above the absolute slack
}

}  // namespace
}  // namespace flexid::app
