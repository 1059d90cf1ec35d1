// The lens model and the checkerboard calibration, on boards rendered here through a known camera.
#include "flexid/tracker/camera_model.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "flexid/tracker/checkerboard.h"
#include "test_board.h"
#include "test_scene.h"

namespace flexid::tracker {
namespace {

using test::BoardRenderer;
using test::kTrueDist;
using test::kTrueK;

// world -> pixel -> world through distortion: 1e-9 m (undistortion is iterated to 1e-14 px; at
// 5e-4 m/px that is far below a nanometre, so 1e-9 m leaves room only for rounding).
TEST(CameraModel, RoundTripWithLensDistortionToNanometres) {
  CameraCalibration c;
  c.planar = {{330.5, 120.25}, 4.0e-4, 12.0};
  c.lens = LensModel{kTrueK, kTrueDist};
  c.lens->validate();
  for (double x : {-0.05, 0.0, 0.031, 0.09})
    for (double y : {-0.06, 0.0, 0.04}) {
      const cv::Point2d w = c.image_to_world(c.world_to_image({x, y}));
      EXPECT_NEAR(w.x, x, 1e-9);
      EXPECT_NEAR(w.y, y, 1e-9);
    }
  // Distortion really moves points (so the round trip tested something).
  EXPECT_GT(cv::norm(c.world_to_image({0.09, -0.06}) - c.planar.world_to_pixel({0.09, -0.06})), 1.0);
}

TEST(CameraModel, ValidateRefusesBadModels) {
  LensModel l{kTrueK, {0.1, 0.2, 0.3}};
  EXPECT_THROW(l.validate(), std::invalid_argument);
  l.dist_coeffs = kTrueDist;
  l.camera_matrix(0, 0) = -1;
  EXPECT_THROW(l.validate(), std::invalid_argument);
}

// Seven views (six tilted, one in the beam's plane, facing the camera at 0.6 m). The plane view's
// scale is Z / f = 0.6 / 800 m per px exactly (a fronto-parallel plane through a pinhole); the
// calibration must recover it within 0.1 %. The reprojection RMS bound, 0.2 px, is what
// cornerSubPix achieves on these rendered boards (0.09 px at 3 x 3 supersampling, 0.15 at 2 x 2).
TEST(Checkerboard, SyntheticBoardWithKnownDistortionRecoversTheScale) {
  const cv::Size size(640, 480);
  const double square = 0.025;
  BoardRenderer r(size, test::frames(3, 2));  // fewer samples under the sanitizers
  std::vector<std::vector<cv::Point2f>> views;
  for (const auto& p : test::board_poses(square)) {
    const cv::Mat img = r.render(p.first, p.second, square);
    auto corners = find_checkerboard(img, {9, 6});
    ASSERT_TRUE(corners) << "board not found in view " << views.size();
    views.push_back(*corners);
  }
  CheckerboardOptions o;
  o.square_m = square;
  const CheckerboardResult res = calibrate_checkerboard(views, size, o);
  const double s_true = 0.6 / 800.0, s = res.calibration.planar.metres_per_px;
  std::printf("reprojection %.4f px, plane fit %.4f px, scale %.6e vs %.6e (%.4f %%), fx %.2f, k1 %.4f\n",
              res.reprojection_rms_px, res.plane_fit_rms_px, s, s_true, 100 * (s / s_true - 1),
              res.calibration.lens->camera_matrix(0, 0), res.calibration.lens->dist_coeffs[0]);
  EXPECT_NEAR(s / s_true, 1.0, 1e-3);
  EXPECT_LT(res.reprojection_rms_px, 0.2);
  // The board's first corner is the origin; a corner 8 squares along the first row is at x = 8 squares.
  const cv::Point2d far = res.calibration.image_to_world(views[0][8]);
  EXPECT_NEAR(std::hypot(far.x, far.y), 8 * square, 1e-3 * 8 * square);
}

}  // namespace
}  // namespace flexid::tracker
