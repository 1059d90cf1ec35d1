// calibration.yaml in both of interface.md's forms: the perspective `cameras:` read against the
// numbers written in the file, read(write(c)) == c exactly, and every error naming file, line and key.
#include "calibration_yaml.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "input_error.h"

namespace flexid::app {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("flexid_cal_" + name + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

// interface.md's example, with the second camera filled in.
const char* kStereo =
    "cameras:                      # one entry: a single perspective camera; two: a stereo pair\n"
    "  - name: left\n"
    "    image_size_px: [1280, 800]\n"
    "    camera_matrix: [[1800.0, 0.0, 640.0], [0.0, 1800.0, 400.0], [0.0, 0.0, 1.0]]\n"
    "    dist_coeffs: [0.0, 0.0, 0.0, 0.0, 0.0]          # OpenCV order k1 k2 p1 p2 k3\n"
    "    rotation: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]    # world -> camera\n"
    "    translation_m: [-0.2, -0.1, 1.5]                  # world -> camera: X_c = R X_w + t\n"
    "  - name: right\n"
    "    image_size_px: [1280, 800]\n"
    "    camera_matrix: [[1790.5, 0.0, 641.25], [0.0, 1791.0, 399.5], [0.0, 0.0, 1.0]]\n"
    "    dist_coeffs: [-0.1, 0.02, 0.001, -0.0005]\n"
    "    rotation: [[0.8, 0, 0.6], [0, -1, 0], [0.6, 0, -0.8]]\n"
    "    translation_m: [-0.5, -0.1, 1.6]\n"
    "reprojection_rms_px: 0.08     # written by `flexid calibrate --stereo`; optional by hand\n";

TEST(CalibrationYaml, ReadsInterfacesStereoExample) {
  const std::string f = write("stereo", kStereo);
  const tracker::CameraCalibration c = read_calibration(f);
  ASSERT_TRUE(c.is_perspective());
  ASSERT_EQ(c.cameras.size(), 2u);
  const tracker::PerspectiveCamera& l = c.cameras[0];
  EXPECT_EQ(l.name, "left");
  EXPECT_EQ(l.image_size, cv::Size(1280, 800));
  EXPECT_EQ(l.camera_matrix, cv::Matx33d(1800.0, 0.0, 640.0, 0.0, 1800.0, 400.0, 0.0, 0.0, 1.0));
  EXPECT_EQ(l.dist_coeffs, std::vector<double>(5, 0.0));
  EXPECT_EQ(l.rotation, cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1));
  EXPECT_EQ(l.translation_m, cv::Vec3d(-0.2, -0.1, 1.5));
  EXPECT_EQ(c.cameras[1].name, "right");
  EXPECT_EQ(c.cameras[1].dist_coeffs, (std::vector<double>{-0.1, 0.02, 0.001, -0.0005}));
  EXPECT_EQ(c.cameras[1].camera_matrix(0, 2), 641.25);
  EXPECT_EQ(c.cameras[1].rotation(2, 2), -0.8);
  ASSERT_TRUE(c.reprojection_rms_px);
  EXPECT_EQ(*c.reprojection_rms_px, 0.08);
  // The file's camera 1 sees world (0.1, 0.05, 0) at (520, 220) (by hand: X_c = (-0.1, -0.15, 1.5)).
  const cv::Point2d p = c.world_to_image(cv::Point2d(0.1, 0.05));
  EXPECT_NEAR(p.x, 520.0, 1e-9);
  EXPECT_NEAR(p.y, 220.0, 1e-9);
  std::filesystem::remove(f);
}

tracker::PerspectiveCamera random_camera(std::mt19937& rng, size_t n_dist, const std::string& name) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  tracker::PerspectiveCamera c;
  c.name = name;
  c.image_size = {1024 + static_cast<int>(rng() % 1000), 700 + static_cast<int>(rng() % 500)};
  c.camera_matrix = {1500 + 300 * u(rng), 0.0, 640 + 10 * u(rng), 0.0, 1500 + 300 * u(rng), 400 + 10 * u(rng), 0.0, 0.0, 1.0};
  for (size_t i = 0; i < n_dist; ++i) c.dist_coeffs.push_back(0.1 * u(rng) / 3.0);
  cv::Rodrigues(cv::Vec3d(3 * u(rng), u(rng), u(rng)), c.rotation);
  c.translation_m = {u(rng) / 7.0, u(rng) / 3.0, 1.0 + u(rng) / 9.0};
  c.validate();
  return c;
}

// Numbers that have no short decimal form (thirds, sevenths, Rodrigues rotations) come back
// bit for bit: operator== compares exactly.
TEST(CalibrationYaml, WriteThenReadGivesTheSameCalibrationExactly) {
  std::mt19937 rng(11);
  std::vector<tracker::CameraCalibration> cases;
  for (size_t n : {0u, 4u, 5u, 8u, 12u, 14u}) {
    tracker::CameraCalibration c;
    c.cameras.push_back(random_camera(rng, n, n == 5 ? "" : "cam \"A\" \\ one: #1"));
    cases.push_back(c);
  }
  tracker::CameraCalibration stereo;
  stereo.cameras = {random_camera(rng, 5, "left"), random_camera(rng, 5, "right")};
  stereo.cameras[1].image_size = {0, 0};  // unknown: no image_size_px written
  stereo.reprojection_rms_px = 1.0 / 3.0;
  cases.push_back(stereo);
  tracker::CameraCalibration planar;
  planar.planar = {{412.0 / 3.0, 96.5 / 7.0}, 5.0e-4 / 3.0, 100.0 / 7.0};
  cases.push_back(planar);
  planar.lens = tracker::LensModel{{800.0 / 3.0, 0.0, 320.0 / 7.0, 0.0, 805.0 / 3.0, 240.0 / 7.0, 0.0, 0.0, 1.0}, {-0.18 / 7.0, 0.05 / 3.0, 1e-3, -5e-4}};
  planar.reprojection_rms_px = 0.09;
  cases.push_back(planar);
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string text = calibration_yaml(cases[i], "case " + std::to_string(i));
    const std::string f = write("rt" + std::to_string(i), text);
    const tracker::CameraCalibration back = read_calibration(f);
    EXPECT_TRUE(back == cases[i]) << "case " << i << ":\n" << text;
    EXPECT_EQ(back.is_perspective(), cases[i].is_perspective());
    std::filesystem::remove(f);
  }
  EXPECT_EQ(calibration_yaml(stereo, "").find("image_size_px"), calibration_yaml(stereo, "").rfind("image_size_px"));  // once
}

std::string error_of(const std::string& name, const std::string& text) {
  const std::string f = write(name, text);
  try {
    read_calibration(f);
  } catch (const InputError& e) {
    std::filesystem::remove(f);
    return e.what();
  }
  std::filesystem::remove(f);
  return "no error";
}

const std::string kCamera =
    "  - name: one\n"                                                        // line 2
    "    image_size_px: [640, 480]\n"                                        // 3
    "    camera_matrix: [[800, 0, 320], [0, 800, 240], [0, 0, 1]]\n"         // 4
    "    dist_coeffs: [-0.1, 0.01, 0, 0, 0]\n"                               // 5
    "    rotation: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]\n"                    // 6
    "    translation_m: [0, 0, 1]\n";                                        // 7

// Each error: the file, the line, and the key (qualified by the camera's place in the list).
TEST(CalibrationYaml, ErrorsNameFileLineAndKey) {
  const auto expect = [](const std::string& name, std::string text, const std::string& where, const std::string& what) {
    const std::string m = error_of(name, text);
    EXPECT_NE(m.find("flexid_cal_" + name), std::string::npos) << m;
    EXPECT_NE(m.find(where), std::string::npos) << "wanted '" << where << "' in: " << m;
    EXPECT_NE(m.find(what), std::string::npos) << "wanted '" << what << "' in: " << m;
  };
  const std::string one = "cameras:\n" + kCamera;
  EXPECT_EQ(error_of("good", one), "no error");
  expect("mixed", "origin_px: [1, 2]\n" + one, ":1:", "'origin_px' belongs to the planar form");
  expect("mixedlens", one + "camera_matrix: [[800, 0, 320], [0, 800, 240], [0, 0, 1]]\n", ":8:", "goes in each camera");
  expect("typo", "cameras:\n" + kCamera + "    rotaton: 1\n", ":8:", "unknown key 'cameras[1].rotaton' (did you mean 'cameras[1].rotation'?)");
  expect("three", "cameras:\n" + kCamera + kCamera + kCamera, ":14:", "a list of 1 camera (perspective) or 2 (a stereo pair, camera 1 first), not 3");
  expect("empty", "cameras: []\n", ":1:", "a list of 1 camera");
  expect("notlist", "cameras: {name: a}\n", ":1:", "'cameras' must be a list");
  expect("entry", "cameras:\n  - 3\n", ":2:", "'cameras[1]' must be a mapping");
  std::string t = one;
  t.replace(t.find("[0, -1, 0]"), 10, "[0, -1, 0.1]");
  expect("rot", t, ":6:", "cameras[1].rotation must be orthonormal");
  t = one;
  t.replace(t.find("[0, 0, -1]]"), 11, "[0, 0, 1]]");
  expect("reflect", t, ":6:", "cameras[1].rotation must have determinant +1");
  t = one;
  t.replace(t.find("[-0.1, 0.01, 0, 0, 0]"), 21, "[-0.1, 0.01, 0]");
  expect("ncoef", t, ":5:", "cameras[1].dist_coeffs must have 0, 4, 5, 8, 12 or 14 numbers");
  t = one;
  t.replace(t.find("[[800, 0, 320]"), 14, "[[800, 3, 320]");
  expect("skew", t, ":4:", "cameras[1].camera_matrix must have no skew");
  t = one;
  t.replace(t.find("[[800, 0, 320], [0, 800, 240]"), 29, "[[800, 0, 320], [0, 800]");
  expect("shape", t, ":4:", "'cameras[1].camera_matrix' must be [[fx, 0, cx]");
  t = one;
  t.replace(t.find("    translation_m: [0, 0, 1]\n"), 29, "");
  expect("notrans", t, ":2:", "missing key 'cameras[1].translation_m'");
  t = one;
  t.replace(t.find("[0, 0, 1]\n"), 10, "[0, 0]\n");
  expect("trans2", t, ":7:", "'cameras[1].translation_m' must be a list of 3 numbers");
  t = one;
  t.replace(t.find("[640, 480]"), 10, "[640.5, 480]");
  expect("size", t, ":3:", "'cameras[1].image_size_px' must be [width, height]");
  expect("second", "cameras:\n" + kCamera + "  - rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n", ":8:", "missing key 'cameras[2].camera_matrix'");
  expect("rms", one + "reprojection_rms_px: -1\n", ":8:", "'reprojection_rms_px' must be a number >= 0");
  // The planar form's errors are as before.
  expect("planar", "origin_px: [1, 2]\nmetres_per_px: -1\nx_axis_deg: 0\n", ":2:", "metres_per_px must be a positive number");
  expect("planarmissing", "metres_per_px: 0.001\nx_axis_deg: 0\n", "", "missing key 'origin_px'");
}

}  // namespace
}  // namespace flexid::app
