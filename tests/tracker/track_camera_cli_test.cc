// `flexid track --calibration CAM.yaml` with a perspective camera (interface.md's `cameras:`): the
// binary on footage rendered here through a known, tilted, distorted camera.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flexid/tracker/perspective_camera.h"
#include "flexid/tracker/render.h"
#include "flexid/tracker/video_writer.h"
#include "../cli_fixture.h"
#include "test_scene.h"

namespace fs = std::filesystem;

namespace flexid::tracker {
namespace {

using flexid::testing::Outcome;
using flexid::testing::lines;
using flexid::testing::read_csv;

class TrackCameraCli : public testing::CliTest {
 protected:
  TrackCameraCli() : CliTest("flexid_track_camera") {}
};

cv::Vec3d normalized(const cv::Vec3d& v) { return v * (1.0 / cv::norm(v)); }

// A camera at `centre` looking at `at`, image v roughly along world -y: R's rows are the camera's
// axes in the world (x = y x z), t = -R C.
PerspectiveCamera look_at(const cv::Vec3d& centre, const cv::Vec3d& at, const cv::Matx33d& k, std::vector<double> dist) {
  const cv::Vec3d z = normalized(at - centre), down(0, -1, 0);
  const cv::Vec3d y = normalized(down - down.dot(z) * z), x = y.cross(z);
  PerspectiveCamera c;
  c.name = "high speed";
  c.camera_matrix = k;
  c.dist_coeffs = std::move(dist);
  c.rotation = {x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]};
  c.translation_m = -(c.rotation * centre);
  c.validate();
  return c;
}

std::string row_text(const cv::Matx33d& m, int i) {
  char b[200];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", m(i, 0), m(i, 1), m(i, 2));
  return b;
}

std::string camera_yaml(const PerspectiveCamera& c, cv::Size size) {
  std::ostringstream o;
  char b[200];
  o << "  - name: " << c.name << "\n    image_size_px: [" << size.width << ", " << size.height << "]\n";
  o << "    camera_matrix: [" << row_text(c.camera_matrix, 0) << ", " << row_text(c.camera_matrix, 1) << ", "
    << row_text(c.camera_matrix, 2) << "]\n    dist_coeffs: [";
  for (size_t i = 0; i < c.dist_coeffs.size(); ++i) o << (i ? ", " : "") << c.dist_coeffs[i];
  o << "]\n    rotation: [" << row_text(c.rotation, 0) << ", " << row_text(c.rotation, 1) << ", " << row_text(c.rotation, 2) << "]\n";
  std::snprintf(b, sizeof b, "    translation_m: [%.17g, %.17g, %.17g]\n", c.translation_m[0], c.translation_m[1], c.translation_m[2]);
  o << b;
  return o.str();
}

// A target moving on a damped ellipse in the world plane z = 0, filmed obliquely (the camera 0.52 m
// from the point it looks at, its axis 48 degrees from the plane's normal; k1 = -0.25: 3 px of
// distortion on the path). Each frame draws the ring target centred on the undistorted projection
// of its world centre (the renderer then applies the lens), so the truth of the footage pixel is
// exactly camera.project(world); the ring is drawn round, not as the ellipse a tilted disk would
// image, which keeps the perspective bias of a disk's centroid out of this test. x_m, y_m must come
// back within 0.05 px of the truth in pixel units (error in m x the camera's local pixels per
// metre): the tracker's centre is good to ~0.02 px on such footage (docs/tracker.md "Accuracy"; read noise
// 1 %, an uneven background), and the ray adds nothing (it is exact to 1e-9 m, see
// perspective_camera_test.cc). The scale along the path changes by more than 10 % (checked): no
// single metres_per_px could stand for it.
TEST_F(TrackCameraCli, OnePerspectiveCameraGivesTheRayOnTheWorldPlane) {
  RenderOptions ro;
  ro.size = {480, 360};
  ro.focal_px = 500.0;
  ro.k1 = -0.25;
  ro.k2 = 0.05;
  const FrameRenderer r(ro);
  const std::vector<double> dist{ro.k1, ro.k2, 0.0, 0.0, 0.0};
  const PerspectiveCamera cam = look_at({0.30, 0.20, 0.35}, {-0.02, -0.01, 0.0}, r.camera_matrix(), dist);
  const PerspectiveCamera ideal = look_at({0.30, 0.20, 0.35}, {-0.02, -0.01, 0.0}, r.camera_matrix(), {});
  std::ofstream(p("cam.yaml")) << "# one camera\ncameras:\n" << camera_yaml(cam, ro.size) << "reprojection_rms_px: 0.05\n";

  const int n = test::frames(40, 12);  // fewer under the sanitizers
  const double fps = 200.0;
  std::vector<cv::Point3d> truth;
  double ppm_min = 1e9, ppm_max = 0, distortion = 0;
  {
    FootageWriter w(p("frames"), fps, ro.size, 8);
    for (int i = 0; i < n; ++i) {
      const double t = i / fps, e = std::exp(-t / 0.5), ph = 2 * M_PI * 5.0 * t;
      const cv::Point3d X(0.06 + 0.08 * e * std::cos(ph), 0.04 * e * std::sin(ph + 0.4), 0.0);
      truth.push_back(X);
      RenderScene s;
      RenderTarget target;
      target.centre_px = ideal.project(X);
      s.targets.push_back(target);
      w.write(r.render({s}, i, t));
      distortion = std::max(distortion, cv::norm(cam.project(X) - ideal.project(X)));
    }
    w.commit();
  }
  // The scale over the designed path (its 40 frames, however many are rendered).
  for (int i = 0; i < 40; ++i) {
    const double t = i / fps, e = std::exp(-t / 0.5), ph = 2 * M_PI * 5.0 * t;
    const cv::Point3d X(0.06 + 0.08 * e * std::cos(ph), 0.04 * e * std::sin(ph + 0.4), 0.0);
    ppm_min = std::min(ppm_min, cam.pixels_per_metre(X));
    ppm_max = std::max(ppm_max, cam.pixels_per_metre(X));
  }
  const Outcome o = run("track " + p("frames") + " --calibration " + p("cam.yaml") + " -o " + p("t.csv"));
  ASSERT_EQ(o.code, 0) << o.err;
  const auto rows = read_csv(p("t.csv"));
  ASSERT_EQ(rows.size(), static_cast<size_t>(n) + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"frame", "t_s", "u_px", "v_px", "x_m", "y_m", "quality", "repeated"}));
  double worst_px = 0, worst_m = 0, worst_uv = 0;
  for (int i = 0; i < n; ++i) {
    const auto& row = rows[static_cast<size_t>(i) + 1];
    ASSERT_EQ(row.size(), 8u);
    EXPECT_EQ(row[7], "0");  // every frame of its own (rendered with noise)
    ASSERT_NE(row[4], "") << "frame " << i << " lost";
    const cv::Point3d& X = truth[static_cast<size_t>(i)];
    const double err = std::hypot(std::stod(row[4]) - X.x, std::stod(row[5]) - X.y);
    worst_m = std::max(worst_m, err);
    worst_px = std::max(worst_px, err * cam.pixels_per_metre(X));
    worst_uv = std::max(worst_uv, cv::norm(cv::Point2d(std::stod(row[2]), std::stod(row[3])) - cam.project(X)));
  }
  std::printf("perspective track: %d frames, worst %.2e m = %.3f px on the plane (pixel %.3f px); scale %.0f-%.0f px/m, "
              "distortion up to %.1f px\n", n, worst_m, worst_px, worst_uv, ppm_min, ppm_max, distortion);
  EXPECT_LT(worst_px, 0.05);
  EXPECT_GT(ppm_max / ppm_min, 1.1);
  EXPECT_GT(distortion, 2.0);
}

TEST_F(TrackCameraCli, StereoPairWithOneVideoAndMixedFormsAreOneLineErrors) {
  RenderOptions ro;
  ro.size = {160, 120};
  const FrameRenderer r(ro);
  {
    FootageWriter w(p("frames"), 100.0, ro.size, 8);
    RenderScene s;
    s.targets.push_back(RenderTarget{{80.0, 60.0}, 6.0, 9.0, 0.95, 0.05});
    w.write(r.render({s}, 0, 0.0));
    w.commit();
  }
  const PerspectiveCamera cam = look_at({0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}, r.camera_matrix(), {});
  std::ofstream(p("stereo.yaml")) << "cameras:\n" << camera_yaml(cam, ro.size) << camera_yaml(cam, ro.size);
  Outcome o = run("track " + p("frames") + " --calibration " + p("stereo.yaml") + " -o " + p("t.csv"));
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("stereo.yaml"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("two footage paths"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(p("t.csv")));
  // Both forms in one file: the planar key's line and name.
  std::ofstream(p("mixed.yaml")) << "cameras:\n" << camera_yaml(cam, ro.size) << "metres_per_px: 0.001\n";
  o = run("track " + p("frames") + " --calibration " + p("mixed.yaml") + " -o " + p("t.csv"));
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("mixed.yaml:8: 'metres_per_px'"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(p("t.csv")));
  // A camera that is not a rotation: its line and key.
  std::string text = "cameras:\n" + camera_yaml(cam, ro.size);
  text.replace(text.find("rotation: [[1"), 13, "rotation: [[2");
  std::ofstream(p("bad.yaml")) << text;
  o = run("track " + p("frames") + " --calibration " + p("bad.yaml") + " -o " + p("t.csv"));
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("bad.yaml:6: cameras[1].rotation must be orthonormal"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace flexid::tracker
