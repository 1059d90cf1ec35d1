// Stereo: the pair's calibration from rendered checkerboard views of two known cameras, the
// triangulation against projected points, and the oblique disk's image centre against its conic.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "flexid/tracker/checkerboard.h"
#include "flexid/tracker/disk_image.h"
#include "flexid/tracker/stereo_calibration.h"
#include "flexid/tracker/triangulation.h"
#include "test_board.h"
#include "test_scene.h"

namespace flexid::tracker {
namespace {

cv::Vec3d unit(const cv::Vec3d& v) { return v * (1.0 / cv::norm(v)); }

// The rotation whose rows are the axes of a camera at `centre` looking at `at` (image v roughly along `down`).
cv::Matx33d look_rotation(const cv::Vec3d& centre, const cv::Vec3d& at, const cv::Vec3d& down) {
  const cv::Vec3d z = unit(at - centre), y = unit(down - down.dot(z) * z), x = y.cross(z);
  return {x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]};
}

double angle_deg(const cv::Matx33d& a, const cv::Matx33d& b) {
  cv::Vec3d r;
  cv::Rodrigues(cv::Mat(a.t() * b), r);
  return cv::norm(r) * 180.0 / M_PI;
}

// Camera 2, in camera 1's frame: 0.15 m to the right, converging on the point 0.6 m ahead of camera 1;
// its own lens where corners are projected instead of rendered.
const cv::Vec3d kCentre2(0.15, 0.01, 0.0);
const cv::Matx33d kK2(790, 0, 318, 0, 792, 243, 0, 0, 1);
const std::vector<double> kDist2{-0.12, 0.04, -0.0004, 0.0002, 0.0};

// The board poses of the single-camera tests, and five more (rvec, tvec in camera 1's frame).
std::vector<std::pair<cv::Vec3d, cv::Vec3d>> stereo_poses(double square) {
  auto p = test::board_poses(square);
  p.insert(p.end(), {{{0.2, 0.25, -0.1}, {-0.11, -0.06, 0.57}}, {{-0.2, 0.3, 0.15}, {-0.1, -0.05, 0.63}},
                     {{0.3, 0.05, 0.2}, {-0.12, -0.08, 0.6}}, {{-0.1, -0.35, -0.1}, {-0.07, -0.06, 0.56}},
                     {{0.25, -0.15, -0.25}, {-0.1, -0.03, 0.61}}});
  return p;
}

// 12 synchronous pairs rendered through the two known cameras (the same lens, 3 x 3 supersampled;
// 9 pairs under the sanitizers). The references are the renderer's cameras: the baseline is
// |C2| = 0.1503 m, camera 2's rotation relative to camera 1 look_rotation(...), and the world frame is
// the board in pair 0: world (x, y, z) = board (bx, -by, -bz), so camera 1's world -> camera rotation
// is R_board diag(1, -1, -1) and its translation the board's. Bounds: RMS 0.1 px (the corners of a
// rendered, blurred, 8-bit board come out to a few hundredths of a pixel), baseline 0.1 %, rotations
// 0.15 degrees (12 views fix each principal point to about a pixel, and 1 px at f = 800 px is
// 0.07 degrees), camera 1's position in the world 2 mm (0.3 % of the 0.6 m stand-off).
TEST(StereoCalibration, RecoversTheRenderedPair) {
  const double square = 0.025;
  const cv::Size size(640, 480);
  const int ss = 3;
  const test::BoardRenderer render(size, ss);  // both cameras: the test board's lens (one renderer: its set-up is the slow part)
  const cv::Matx33d rel = look_rotation(kCentre2, {0, 0, 0.6}, {0, 1, 0});
  const cv::Vec3d trel = -(rel * kCentre2);
  auto poses = stereo_poses(square);
  poses.resize(static_cast<size_t>(test::frames(12, 9)));
  std::vector<StereoViewPair> views;
  for (const auto& [rv, tv] : poses) {
    cv::Matx33d rb;
    cv::Rodrigues(rv, rb);
    cv::Vec3d rv2;
    cv::Rodrigues(cv::Mat(rel * rb), rv2);
    StereoViewPair p;
    p.corners1 = find_checkerboard(render.render(rv, tv, square), {9, 6});
    p.corners2 = find_checkerboard(render.render(rv2, rel * tv + trel, square), {9, 6});
    views.push_back(p);
  }
  StereoCalibrationOptions o;
  o.square_m = square;
  const StereoCalibrationResult r = calibrate_stereo(views, size, size, o);
  ASSERT_EQ(r.used.size(), poses.size());
  cv::Matx33d rb0;
  cv::Rodrigues(poses[0].first, rb0);
  const cv::Matx33d r1_true = rb0 * cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  const double baseline_err = std::abs(r.baseline_m() - cv::norm(kCentre2)) / cv::norm(kCentre2);
  const double rel_err = angle_deg(r.camera2.rotation * r.camera1.rotation.t(), rel);
  const double r1_err = angle_deg(r.camera1.rotation, r1_true);
  const double c1_err = cv::norm(r.camera1.centre_m() - cv::Point3d(-(r1_true.t() * poses[0].second)));
  std::printf("stereo calibration: %zu pairs, RMS %.4f px, baseline %.6f m (%.4f %%), relative rotation %.4f deg, camera 1 %.4f deg "
              "and %.2e m off, fx %.2f / %.2f px, principal points off by %.2f / %.2f px\n", r.used.size(), r.reprojection_rms_px,
              r.baseline_m(), 100 * baseline_err, rel_err, r1_err, c1_err, r.camera1.camera_matrix(0, 0), r.camera2.camera_matrix(0, 0),
              std::hypot(r.camera1.camera_matrix(0, 2) - 322, r.camera1.camera_matrix(1, 2) - 238),
              std::hypot(r.camera2.camera_matrix(0, 2) - 322, r.camera2.camera_matrix(1, 2) - 238));
  EXPECT_LE(r.reprojection_rms_px, 0.1);
  EXPECT_LE(baseline_err, 1e-3);
  EXPECT_LE(rel_err, 0.15);
  EXPECT_LE(r1_err, 0.15);
  EXPECT_LE(c1_err, 2e-3);
}

// Corners projected (no rendering) through two cameras; pairs where a camera "misses" the board.
std::vector<StereoViewPair> projected_pairs(size_t n) {
  std::vector<cv::Point3f> board;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 9; ++i) board.emplace_back(0.025f * i, 0.025f * j, 0.0f);
  const cv::Matx33d rel = look_rotation(kCentre2, {0, 0, 0.6}, {0, 1, 0});
  std::vector<StereoViewPair> out;
  auto poses = stereo_poses(0.025);
  for (size_t k = 0; k < n; ++k) {
    const auto& [rv, tv] = poses[k % poses.size()];
    cv::Matx33d rb;
    cv::Rodrigues(rv, rb);
    cv::Vec3d rv2;
    cv::Rodrigues(cv::Mat(rel * rb), rv2);
    StereoViewPair p;
    std::vector<cv::Point2f> a, b;
    cv::projectPoints(board, rv, tv, test::kTrueK, test::kTrueDist, a);
    cv::projectPoints(board, rv2, rel * tv - rel * kCentre2, kK2, kDist2, b);
    p.corners1 = a, p.corners2 = b, p.frame = static_cast<long>(10 * k);
    out.push_back(p);
  }
  return out;
}

TEST(StereoCalibration, TooFewPairsAndALargeRmsNameTheFrames) {
  auto v = projected_pairs(6);
  v[1].corners1.reset(), v[2].corners2.reset(), v[4].corners2.reset();
  StereoCalibrationOptions o;
  o.square_m = 0.025;
  try {
    calibrate_stereo(v, {640, 480}, {640, 480}, o);
    FAIL() << "3 usable pairs accepted";
  } catch (const StereoCalibrationError& e) {
    EXPECT_STREQ(e.what(), "the board is seen by both cameras in 3 of 6 view pairs; at least 4 are needed; camera 1 misses the board "
                           "in frame 10; camera 2 misses the board in frames 20, 40");
  }
  v = projected_pairs(6);
  v[0].corners1.reset();
  try {
    calibrate_stereo(v, {640, 480}, {640, 480}, o);
    FAIL() << "a world view without the board accepted";
  } catch (const StereoCalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("the world view, pair 0 (frame 0), does not show the board in both cameras"), std::string::npos) << e.what();
  }
  // Camera 2's corners of frame 30 from another instant: the board moved about 3 cm between the exposures.
  v = projected_pairs(6);
  for (auto& c : *v[3].corners2) c.x += 40.0f, c.y -= 15.0f;
  try {
    calibrate_stereo(v, {640, 480}, {640, 480}, o);
    FAIL() << "an inconsistent pair accepted";
  } catch (const StereoCalibrationError& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("the worst view pairs: frame 30 ("), std::string::npos) << e.what();
  }
}

PerspectiveCamera camera(const cv::Vec3d& centre, const cv::Matx33d& k, std::vector<double> dist) {
  PerspectiveCamera c;
  c.camera_matrix = k;
  c.dist_coeffs = std::move(dist);
  c.rotation = look_rotation(centre, {0, 0, 0}, {0, -1, 0});
  c.translation_m = -(c.rotation * centre);
  c.validate();
  return c;
}

// Exact pixels of known points through two distorted cameras 1.5 m away: the point comes back to
// 1e-9 m (rounding of ~1e-12 px is all there is) with a reprojection RMS under 1e-9 px; with
// 0.1 px of error on one coordinate, the RMS is what no point explains (the part across the
// epipolar line, shared by the four coordinates): below 0.05 px. Parallel rays are an error.
TEST(Triangulation, ProjectedPointsComeBackExactly) {
  const cv::Matx33d k(5000, 0, 640, 0, 5000, 400, 0, 0, 1);
  const PerspectiveCamera c1 = camera({-0.3, 0.5, 1.4}, k, {-0.1, 0.2, 0.0005, -0.0002, 0.0});
  const PerspectiveCamera c2 = camera({0.35, 0.45, 1.35}, k, {0.08, -0.1, 0.0, 0.0003, 0.0});
  double worst = 0;
  for (const cv::Point3d& x : {cv::Point3d(0, 0, 0), cv::Point3d(0.03, -0.02, 0.01), cv::Point3d(-0.05, 0.04, -0.02)}) {
    const Triangulation t = triangulate(c1, c2, c1.project(x), c2.project(x));
    worst = std::max(worst, cv::norm(t.world_m - x));
    EXPECT_LT(t.reprojection_rms_px, 1e-9);
  }
  EXPECT_LT(worst, 1e-9);
  const Triangulation t = triangulate(c1, c2, c1.project({0, 0, 0}) + cv::Point2d(0.1, 0), c2.project({0, 0, 0}));
  EXPECT_LT(t.reprojection_rms_px, 0.05);
  PerspectiveCamera beside = c1;  // the same camera 0.1 m to the side: the same pixel is a parallel ray
  beside.translation_m[0] -= 0.1;
  EXPECT_THROW(triangulate(c1, beside, {640, 400}, {640, 400}), std::invalid_argument);
}

// The centre of the image conic of a circle through an undistorted pinhole camera, from the
// homography of the circle's plane: C* = H Q* H^T with Q* = diag(r^2, r^2, -1) (the dual conic),
// whose centre is (C*_13, C*_23) / C*_33. The sampled polygon's centroid must agree to 1e-4 px
// (its error is of order the offset times (2 pi / 256)^2); the offset itself is 0.05-0.3 px here.
TEST(DiskImage, OffsetIsTheConicCentre) {
  const cv::Matx33d k(5000, 0, 640, 0, 5000, 400, 0, 0, 1);
  for (const cv::Vec3d& centre : {cv::Vec3d(-0.3, 0.5, 1.4), cv::Vec3d(0.6, 0.2, 1.2)}) {
    const PerspectiveCamera c = camera(centre, k, {});
    const Disk d{{0.02, -0.01, 0.0}, {0, 0, 1}, 0.0105};
    const cv::Point2d off = disk_image_offset(c, d);
    const cv::Vec3d o = c.to_camera(d.centre_m);
    const cv::Vec3d e1(c.rotation(0, 0), c.rotation(1, 0), c.rotation(2, 0)), e2(c.rotation(0, 1), c.rotation(1, 1), c.rotation(2, 1));
    const cv::Matx33d h = k * cv::Matx33d(e1[0], e2[0], o[0], e1[1], e2[1], o[1], e1[2], e2[2], o[2]);
    const cv::Matx33d dual = h * cv::Matx33d(d.radius_m * d.radius_m, 0, 0, 0, d.radius_m * d.radius_m, 0, 0, 0, -1) * h.t();
    const cv::Point2d conic_centre(dual(0, 2) / dual(2, 2), dual(1, 2) / dual(2, 2));
    const cv::Point2d truth = conic_centre - c.project(d.centre_m);
    std::printf("disk offset %.5f, %.5f px; conic %.5f, %.5f px\n", off.x, off.y, truth.x, truth.y);
    EXPECT_GT(cv::norm(truth), 0.03);
    EXPECT_LT(cv::norm(off - truth), 1e-4);
  }
}

}  // namespace
}  // namespace flexid::tracker
