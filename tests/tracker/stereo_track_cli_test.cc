// `flexid track LEFT RIGHT --calibration STEREO.yaml`: footage rendered through two known cameras
// (stereo_scene.h), the triangulated path against the rendered one.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../cli_fixture.h"
#include "stereo_scene.h"
#include "test_scene.h"

namespace flexid::tracker {
namespace {

using flexid::testing::Outcome;
using flexid::testing::read_csv;

class StereoTrackCli : public testing::CliTest {
 protected:
  StereoTrackCli() : CliTest("flexid_stereo_track") {}
};

struct PathError {
  double rms_m = 0, bias_m = 0, reprojection_rms_px = 0;
  size_t found = 0;
};

PathError compare(const std::string& csv, const std::vector<cv::Point3d>& truth) {
  const auto rows = read_csv(csv);
  EXPECT_EQ(rows.size(), truth.size() + 1);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"frame", "t_s", "u_px", "v_px", "x_m", "y_m", "quality", "z_m", "u2_px", "v2_px",
                                               "reprojection_px", "repeated"}));
  PathError e;
  cv::Point3d mean(0, 0, 0);
  double se = 0, sr = 0;
  for (size_t i = 1; i < rows.size() && i <= truth.size(); ++i) {
    if (rows[i].size() != 12 || rows[i][4].empty()) continue;
    const cv::Point3d d = cv::Point3d(std::stod(rows[i][4]), std::stod(rows[i][5]), std::stod(rows[i][7])) - truth[i - 1];
    mean += d, se += d.dot(d), sr += std::pow(std::stod(rows[i][10]), 2), ++e.found;
  }
  if (!e.found) return e;
  const double n = static_cast<double>(e.found);
  e.rms_m = std::sqrt(se / n), e.bias_m = cv::norm(mean / n), e.reprojection_rms_px = std::sqrt(sr / n);
  return e;
}

// 30 frames (8 under the sanitizers) of a 30-mm ring target (light disk 21 mm) moving +-12 x 8 x 5 mm,
// 1.5 m from two cameras 26-28 degrees off its normal, 0.30 mm per pixel. Truth: the rendered path.
// Without the correction each view's centre is the centre of the disk's image ellipse, not the
// image of the disk's centre (about 0.2 px here): the 3D path is biased (by about 0.07 mm; the two
// views' offsets are nearly those of one displaced point, so the reprojection error hardly shows
// it). With --target-diameter-m the bias must fall to under a third, the RMS 3D error be within
// 0.1 mm and the reprojection RMS within 0.05 px.
TEST_F(StereoTrackCli, TriangulatesTheRenderedPathAndTheDiskCorrectionRemovesItsBias) {
  const int n = test::frames(30, 8);
  const auto truth = test::write_stereo_footage(p("left"), p("right"), p("stereo.yaml"), n, {320, 240});
  Outcome o = run("track " + p("left") + " " + p("right") + " --calibration " + p("stereo.yaml") + " --fps 500 -o " + p("raw.csv"));
  ASSERT_EQ(o.code, 0) << o.err;
  o = run("track " + p("left") + " " + p("right") + " --calibration " + p("stereo.yaml") +
          " --fps 500 --target-diameter-m 0.03 --target-ring 0.3 -o " + p("corrected.csv"));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find("oblique-disk correction up to"), std::string::npos) << o.err;
  const PathError raw = compare(p("raw.csv"), truth), fixed = compare(p("corrected.csv"), truth);
  std::printf("stereo track, %d frames: without correction RMS %.2e m, bias %.2e m, reprojection %.4f px; with it RMS %.2e m, "
              "bias %.2e m, reprojection %.4f px\n", n, raw.rms_m, raw.bias_m, raw.reprojection_rms_px, fixed.rms_m, fixed.bias_m,
              fixed.reprojection_rms_px);
  EXPECT_EQ(fixed.found, static_cast<size_t>(n));
  EXPECT_LE(fixed.rms_m, 1e-4);
  EXPECT_LE(fixed.reprojection_rms_px, 0.05);
  EXPECT_LT(fixed.bias_m, raw.bias_m / 3);
}

}  // namespace
}  // namespace flexid::tracker
