// flexid calibrate --points: the scale from two points a known distance apart against hand-computed
// values, its standard uncertainty against a numerical propagation and a Monte Carlo of perturbed
// points, and bad input refused in one line with nothing written.
#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "calibration_yaml.h"
#include "../cli_fixture.h"
#include "ruler_calibration.h"

namespace flexid::app {
namespace {

using flexid::testing::CliTest;
namespace fs = std::filesystem;

class CalibratePoints : public CliTest {
 protected:
  CalibratePoints() : CliTest("flexid_calpts") {}
};

// (100, 200) to (400, 600) is a 3-4-5 triangle: 500 px exactly; 0.25 m over it is 5e-4 m/px.
TEST_F(CalibratePoints, ThreeFourFiveTriangleGivesTheExactScale) {
  const auto o = run("calibrate --points 100,200 400,600 --distance-m 0.25 --x-axis-deg 12.5 -o " + p("cal.yaml"));
  ASSERT_EQ(o.code, 0) << o.err;
  const tracker::CameraCalibration c = read_calibration(p("cal.yaml"));
  // Tolerance: a few ulp of the division 0.25 / 500.
  EXPECT_NEAR(c.planar.metres_per_px, 5e-4, 1e-18);
  EXPECT_EQ(c.planar.origin_px, cv::Point2d(100, 200));  // the first point by default
  EXPECT_EQ(c.planar.x_axis_deg, 12.5);
  // sqrt(2) * 0.5 px / 500 px relative, by hand: 5e-4 * 1.41421356237e-3 = 7.07106781e-7 m/px.
  const std::string text = flexid::testing::slurp(p("cal.yaml"));
  const size_t at = text.find("scale_std_m_per_px: ");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_NEAR(std::stod(text.substr(at + 20)), 7.0710678118654757e-7, 1e-15);
}

TEST_F(CalibratePoints, OriginAndAngleAsGiven) {
  ASSERT_EQ(run("calibrate --points 10,10 10,90 --distance-m 0.4 --origin 5.5,7.25 -o " + p("cal.yaml")).code, 0);
  const tracker::CameraCalibration c = read_calibration(p("cal.yaml"));
  EXPECT_NEAR(c.planar.metres_per_px, 0.4 / 80.0, 1e-18);
  EXPECT_EQ(c.planar.origin_px, cv::Point2d(5.5, 7.25));
  // From (10, 10) straight down the image to (10, 90): image v runs down, so -90 degrees.
  EXPECT_NEAR(c.planar.x_axis_deg, -90.0, 1e-12);
}

// your-footage.md's worked example, by hand there: 0.300 m over 599.61 px = 5.0032e-4 m/px,
// atan2(11.5, 599.5) = 1.099 degrees; tolerances the example's last digit.
TEST_F(CalibratePoints, WorkedExampleOfTheGuide) {
  ASSERT_EQ(run("calibrate --points 118.4,640.2 717.9,628.7 --distance-m 0.300 --origin 78.4,641.0 -o " + p("cal.yaml")).code, 0);
  const tracker::CameraCalibration c = read_calibration(p("cal.yaml"));
  EXPECT_NEAR(c.planar.metres_per_px, 5.0032e-4, 0.00005e-4);
  EXPECT_NEAR(c.planar.x_axis_deg, 1.099, 0.0005);
  EXPECT_EQ(c.planar.origin_px, cv::Point2d(78.4, 641.0));
}

// The analytic standard uncertainty against central differences of D / |p2 - p1| in each of the
// four coordinates (independent, each sigma), plus the distance's own relative uncertainty.
TEST(RulerCalibration, UncertaintyMatchesNumericalPropagation) {
  RulerInput in;
  in.p1_px = {37.0, 512.0};
  in.p2_px = {611.0, 140.0};
  in.distance_m = 0.31;
  in.point_std_px = 0.7;
  in.distance_std_m = 2e-4;
  const RulerCalibration r = calibration_from_points(in);
  const auto scale = [&](double du1, double dv1, double du2, double dv2) {
    return in.distance_m / std::hypot(in.p2_px.x + du2 - in.p1_px.x - du1, in.p2_px.y + dv2 - in.p1_px.y - dv1);
  };
  const double h = 1e-3;
  const double g[4] = {(scale(h, 0, 0, 0) - scale(-h, 0, 0, 0)) / (2 * h), (scale(0, h, 0, 0) - scale(0, -h, 0, 0)) / (2 * h),
                       (scale(0, 0, h, 0) - scale(0, 0, -h, 0)) / (2 * h), (scale(0, 0, 0, h) - scale(0, 0, 0, -h)) / (2 * h)};
  double var = 0;
  for (double d : g) var += d * d * in.point_std_px * in.point_std_px;
  const double ds_dD = 1.0 / std::hypot(in.p2_px.x - in.p1_px.x, in.p2_px.y - in.p1_px.y);
  var += ds_dD * ds_dD * in.distance_std_m * in.distance_std_m;
  // Central differences are exact to O(h^2 / L^2) ~ 3e-12 relative.
  EXPECT_NEAR(r.scale_std_m_per_px, std::sqrt(var), 1e-9 * std::sqrt(var));
}

// A Monte Carlo of clicks perturbed by N(0, sigma) in each coordinate: the sample standard deviation
// of D / L against the propagated one. 40000 samples: the estimate's relative error is about
// 1 / sqrt(2 N) = 0.35 %; the second-order terms at sigma / L = 0.03 are ~0.1 %; tolerance 2 %.
TEST(RulerCalibration, UncertaintyMatchesMonteCarlo) {
  RulerInput in;
  in.p1_px = {20.0, 30.0};
  in.p2_px = {56.0, 78.0};  // 60 px apart
  in.distance_m = 0.05;
  in.point_std_px = 1.8;
  const RulerCalibration r = calibration_from_points(in);
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> n(0.0, in.point_std_px);
  const int N = 40000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < N; ++i) {
    const double du = in.p2_px.x + n(rng) - in.p1_px.x - n(rng), dv = in.p2_px.y + n(rng) - in.p1_px.y - n(rng);
    const double s = in.distance_m / std::hypot(du, dv);
    sum += s;
    sum2 += s * s;
  }
  const double mean = sum / N, sd = std::sqrt((sum2 - N * mean * mean) / (N - 1));
  EXPECT_NEAR(r.scale_std_m_per_px / sd, 1.0, 0.02) << r.scale_std_m_per_px << " vs " << sd;
  EXPECT_NEAR(mean / r.planar.metres_per_px, 1.0, 0.005);
}

TEST(RulerCalibration, PixelPairs) {
  EXPECT_EQ(*parse_pixel_pair("412,96.5"), cv::Point2d(412, 96.5));
  EXPECT_EQ(*parse_pixel_pair("-1e1,2"), cv::Point2d(-10, 2));
  for (const char* bad : {"", "412", "412,", ",96", "412;96", "412,96,3", "412,96x", "nan,1", "1,inf", "a,b"})
    EXPECT_FALSE(parse_pixel_pair(bad)) << bad;
}

// Each mistake: exit 2, one line naming the option, and no calibration written.
TEST_F(CalibratePoints, BadInputRefusedAndNothingWritten) {
  const std::string out = " -o " + p("cal.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--points 100,200 100,200 --distance-m 0.25", "--points: the two points are the same"},
      {"--points 100,200 100.001,200 --distance-m 0.25", "--points: the two points are the same"},
      {"--points 100,200 400,600 --distance-m 0", "--distance-m: must be a positive number (> 0), not '0'"},
      {"--points 100,200 400,600 --distance-m -0.1", "--distance-m: must be a positive number (> 0)"},
      {"--points '100;200' 400,600 --distance-m 0.25", "--points: '100;200' must be U,V"},
      {"--points 100,200 400 --distance-m 0.25", "--points: '400' must be U,V"},
      {"--points 100,200,3 400,600 --distance-m 0.25", "--points: '100,200,3' must be U,V"},
      {"--points 100,200 400,600", "--distance-m is required"},
      {"--points 100,200 400,600 --distance-m 0.25 --origin 3", "--origin: '3' must be U,V"},
      {"--points 100,200 400,600 --distance-m 0.25 --square-m 0.02", "--square-m: belongs to the checkerboard"},
      {"--points 100,200 400,600 --distance-m 0.25 --point-std-px -1", "--point-std-px: must be a number >= 0"},
      {"imgs/ --square-m 0.02 --distance-m 0.25", "--distance-m: belongs to the calibration from two points"},
      {"--square-m 0.02", "input is required"},
  };
  for (const auto& [args, expected] : cases) {
    const auto o = run("calibrate " + args + out);
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_NE(o.err.find(expected), std::string::npos) << args << ": " << o.err;
    EXPECT_EQ(flexid::testing::lines(o.err), 1) << args << ": " << o.err;
    EXPECT_FALSE(fs::exists(p("cal.yaml"))) << args;
  }
  // The checkerboard form still says what it always said.
  const auto o = run("calibrate imgs/" + out);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("flexid calibrate: --square-m is required (see flexid calibrate --help)"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace flexid::app
