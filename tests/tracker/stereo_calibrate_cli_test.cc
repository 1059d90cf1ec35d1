// `flexid calibrate --stereo LEFT RIGHT`: rendered board footage of two known cameras in, a
// `cameras:` file out whose pair matches the renderer's.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "../cli_fixture.h"
#include "flexid/tracker/video_writer.h"
#include "test_board.h"
#include "test_scene.h"

namespace flexid::tracker {
namespace {

using flexid::testing::Outcome;

class StereoCalibrateCli : public testing::CliTest {
 protected:
  StereoCalibrateCli() : CliTest("flexid_stereo_calibrate") {}
};

struct Pose {
  cv::Matx33d r;
  cv::Vec3d t;
};

// The cameras' rotation and translation_m as written, in order.
std::vector<Pose> read_poses(const std::string& file) {
  std::ifstream in(file);
  std::vector<Pose> out;
  std::string line;
  Pose p;
  while (std::getline(in, line)) {
    cv::Matx33d& r = p.r;
    if (std::sscanf(line.c_str(), " rotation: [[%lf, %lf, %lf], [%lf, %lf, %lf], [%lf, %lf, %lf]]", &r(0, 0), &r(0, 1), &r(0, 2), &r(1, 0),
                    &r(1, 1), &r(1, 2), &r(2, 0), &r(2, 1), &r(2, 2)) == 9)
      continue;
    if (std::sscanf(line.c_str(), " translation_m: [%lf, %lf, %lf]", &p.t[0], &p.t[1], &p.t[2]) == 3) out.push_back(p);
  }
  return out;
}

// Seven pairs (the single-camera tests' board poses; camera 2 0.12 m to the right, turned to the
// board) as two PNG folders, 2 x 2 supersampled. The file must hold both cameras, the RMS (bound
// 0.15 px: fewer, coarser views than the library's test), and the renderer's baseline |C2| =
// 0.12 m within 0.5 %, the world frame (the board in frame 0, then with --world-view 3 in frame 3)
// within 2 mm of camera 1's true centre.
TEST_F(StereoCalibrateCli, WritesThePairAsCameras) {
  const double square = 0.025;
  const cv::Size size(640, 480);
  const test::BoardRenderer render(size, 2);
  const cv::Vec3d c2(0.12, 0.0, 0.0), ahead(0, 0, 0.6);
  const cv::Vec3d z = (ahead - c2) * (1.0 / cv::norm(ahead - c2)), y(0, 1, 0), x = y.cross(z);
  const cv::Matx33d rel(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);
  const auto poses = test::board_poses(square);
  {
    FootageWriter w1(p("left"), 10.0, size, 8), w2(p("right"), 10.0, size, 8);
    for (const auto& [rv, tv] : poses) {
      cv::Matx33d rb;
      cv::Rodrigues(rv, rb);
      cv::Vec3d rv2;
      cv::Rodrigues(cv::Mat(rel * rb), rv2);
      w1.write(render.render(rv, tv, square));
      w2.write(render.render(rv2, rel * (tv - c2), square));
    }
    w1.commit();
    w2.commit();
  }
  const Outcome o = run("calibrate --stereo " + p("left") + " " + p("right") + " --square-m 0.025 -o " + p("stereo.yaml"));
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string text = flexid::testing::slurp(p("stereo.yaml"));
  double rms = -1;
  const size_t at = text.find("reprojection_rms_px: ");
  ASSERT_NE(at, std::string::npos) << text;
  std::sscanf(text.c_str() + at, "reprojection_rms_px: %lf", &rms);
  const auto cams = read_poses(p("stereo.yaml"));
  ASSERT_EQ(cams.size(), 2u) << text;
  const auto centre = [](const Pose& q) { return -(q.r.t() * q.t); };
  const double baseline = cv::norm(centre(cams[0]) - centre(cams[1]));
  cv::Matx33d rb0;
  cv::Rodrigues(poses[0].first, rb0);
  const cv::Vec3d c1_true = -((rb0 * cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1)).t() * poses[0].second);
  std::printf("calibrate --stereo: RMS %.4f px, baseline %.6f m, camera 1 %.2e m off\n", rms, baseline, cv::norm(centre(cams[0]) - c1_true));
  EXPECT_LE(rms, 0.15);
  EXPECT_NEAR(baseline, 0.12, 0.005 * 0.12);
  EXPECT_LT(cv::norm(centre(cams[0]) - c1_true), 2e-3);
  EXPECT_NE(text.find("name: \"left\""), std::string::npos);
  // --world-view 3: the world is the board of frame 3, camera 1 where that pose puts it.
  const Outcome o3 = run("calibrate --stereo " + p("left") + " " + p("right") + " --square-m 0.025 --world-view 3 -o " + p("w3.yaml"));
  ASSERT_EQ(o3.code, 0) << o3.err;
  const auto cams3 = read_poses(p("w3.yaml"));
  ASSERT_EQ(cams3.size(), 2u);
  cv::Matx33d rb3;
  cv::Rodrigues(poses[3].first, rb3);
  const cv::Vec3d c1_true3 = -((rb3 * cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1)).t() * poses[3].second);
  EXPECT_LT(cv::norm(centre(cams3[0]) - c1_true3), 2e-3) << cv::norm(centre(cams3[0]) - c1_true3);
  EXPECT_NE(o3.err.find("world = the board in frame 3"), std::string::npos) << o3.err;
}

}  // namespace
}  // namespace flexid::tracker
