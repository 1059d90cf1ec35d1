// `flexid track` and `flexid calibrate` as a user runs them: the binary on footage written here.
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
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "flexid/tracker/photron.h"
#include "test_board.h"
#include "../cli_fixture.h"
#include "test_scene.h"

namespace fs = std::filesystem;

namespace flexid::tracker {
namespace {

using flexid::testing::Outcome;
using flexid::testing::lines;
using flexid::testing::read_csv;

class TrackCli : public testing::CliTest {
 protected:
  TrackCli() : CliTest("flexid_track_cli") {}
};

cv::Mat target_frame(cv::Point2d c, cv::RNG& rng, bool hide = false) {
  test::Scene s(120, 90, 120.0);
  s.disk_ring(c, {});
  if (hide) s.square(c, 12.0, 120.0);
  return test::expose(s.image(), {}, 1.0, rng);
}

TEST_F(TrackCli, ImageFolderTakesFpsFromAFileOrRefusesWithOneLine) {
  cv::RNG rng(1);
  fs::create_directories(p("frames"));
  for (int i = 0; i < 12; ++i) cv::imwrite(p("frames/f" + std::to_string(i) + ".png"), target_frame({60.0 + 0.5 * i, 45.0}, rng));
  Outcome r = run("track " + p("frames") + " -o " + p("t.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(p("frames")), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--fps"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p("t.csv")));
  std::ofstream(p("frames/fps")) << "250\n";
  r = run("track " + p("frames") + " -o " + p("t.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv(p("t.csv"));
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[11][0], "10");
  EXPECT_NEAR(std::stod(rows[11][1]), 10 / 250.0, 1e-12);
  EXPECT_NEAR(std::stod(rows[11][2]), 65.0, 0.05);
  EXPECT_EQ(rows[11][4], "");  // no calibration: x_m, y_m empty
}

/// A folder with frame 4's file deleted and frame 7's a truncated PNG: every frame has its row, those
/// two lost (empty cells, quality 0), the others where the target is; the summary counts them.
TEST_F(TrackCli, MissingAndTruncatedImagesAreLostFrames) {
  cv::RNG rng(2);
  fs::create_directories(p("frames"));
  for (int i = 0; i < 12; ++i) cv::imwrite(p("frames/f" + std::to_string(i) + ".png"), target_frame({50.0 + 1.5 * i, 45.0}, rng));
  fs::remove(p("frames/f4.png"));
  fs::resize_file(p("frames/f7.png"), fs::file_size(p("frames/f7.png")) / 3);
  const Outcome r = run("track " + p("frames") + " --fps 100 -o " + p("t.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("the numbering skips 1 number(s) (4)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 frame(s) cannot be read (lost): 4, 7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("found in 10 of 12 frames"), std::string::npos) << r.err;
  const auto rows = read_csv(p("t.csv"));
  ASSERT_EQ(rows.size(), 13u);
  for (int i = 0; i < 12; ++i) {
    const auto& row = rows[static_cast<size_t>(i) + 1];
    EXPECT_EQ(row[0], std::to_string(i));
    if (i == 4 || i == 7) {
      EXPECT_EQ(row[2], "") << i;
      EXPECT_EQ(row[6], "0") << i;
    } else {
      EXPECT_NEAR(std::stod(row[2]), 50.0 + 1.5 * i, 0.05) << i;  // noise 1 grey level: ~0.01 px
    }
  }
}

TEST_F(TrackCli, TruncatedMrawNeedsPartialAndThenKeepsTheFramesBefore) {
  cv::RNG rng(2);
  const std::string cih =
      "Record Rate(fps) : 20000\nTotal Frame : 10\nSave Step : 4\nImage Width : 120\nImage Height : 90\nColor Type : Mono\n"
      "Color Bit : 12\nFile Format : MRaw\n";
  std::ofstream(p("rec.cih")) << cih;
  const PhotronHeader h = parse_cih(cih);
  std::vector<uint8_t> all;
  for (int i = 0; i < 10; ++i) {
    cv::Mat f = target_frame({50.0 + i, 40.0}, rng), f12;
    f.convertTo(f12, CV_16U, 16.0);
    std::vector<uint8_t> b(h.frame_bytes());
    pack_mraw_frame(h, f12, b.data());
    all.insert(all.end(), b.begin(), b.end());
  }
  all.resize(6 * h.frame_bytes() + 1000);
  std::ofstream(p("rec.mraw"), std::ios::binary).write(reinterpret_cast<const char*>(all.data()), static_cast<std::streamsize>(all.size()));
  Outcome r = run("track " + p("rec.cih") + " -o " + p("t.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("rec.cih"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p("t.csv")));
  r = run("track " + p("rec.cih") + " --partial -o " + p("t.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("Save Step 4"), std::string::npos) << r.err;  // 20000 / 4 = 5000 fps, said
  const auto rows = read_csv(p("t.csv"));
  ASSERT_EQ(rows.size(), 7u);  // header + the 6 whole frames
  EXPECT_NEAR(std::stod(rows[6][1]), 5 / 5000.0, 1e-12);
  EXPECT_NEAR(std::stod(rows[6][2]), 55.0, 0.02);
}

TEST_F(TrackCli, TwoTargetsWithLostFramesKeepTheirRowsEmpty) {
  cv::RNG rng(3);
  fs::create_directories(p("f"));
  for (int i = 0; i < 16; ++i) {
    test::Scene s(200, 90, 120.0);
    s.disk_ring({40.0 + 0.3 * i, 45.0}, {});
    s.disk_ring({150.0, 40.0 + 0.2 * i}, {});
    if (i >= 5 && i <= 10) s.square({150.0, 40.0 + 0.2 * i}, 12.0, 120.0);
    cv::imwrite(p("f/" + std::to_string(i) + ".tif"), test::expose(s.image(), {}, 1.0, rng));
  }
  std::ofstream(p("cal.yaml")) << "origin_px: [10.0, 45.0]\nmetres_per_px: 0.001\nx_axis_deg: 0.0\n";
  const Outcome r = run("track " + p("f") + " --fps 1000 --targets 2 --calibration " + p("cal.yaml") + " -o " + p("t.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("lost in frames 5-10"), std::string::npos) << r.err;
  const auto rows = read_csv(p("t.csv"));
  ASSERT_EQ(rows.size(), 17u);
  const std::vector<std::string> head{"frame", "t_s", "u_px", "v_px", "x_m", "y_m", "quality", "u2_px", "v2_px", "x2_m", "y2_m", "quality2", "repeated"};
  EXPECT_EQ(rows[0], head);
  for (int i = 0; i < 16; ++i) {
    const auto& row = rows[static_cast<size_t>(i) + 1];
    ASSERT_EQ(row.size(), 13u);
    EXPECT_EQ(row[12], "0");
    EXPECT_NEAR(std::stod(row[4]), (40.0 + 0.3 * i - 10.0) * 0.001, 5e-5);
    if (i >= 5 && i <= 10) {
      for (int k = 7; k < 11; ++k) EXPECT_EQ(row[static_cast<size_t>(k)], "") << i;
      EXPECT_EQ(row[11], "0");
    } else {
      EXPECT_NEAR(std::stod(row[8]), 40.0 + 0.2 * i, 0.05) << i;
      EXPECT_GT(std::stod(row[11]), 0.9);
    }
  }
}

TEST_F(TrackCli, BadOptionsAreOneLineErrors) {
  cv::RNG rng(4);
  fs::create_directories(p("f"));
  cv::imwrite(p("f/0.png"), target_frame({60, 45}, rng));
  std::ofstream(p("cal.yaml")) << "origin_px: [10.0, 45.0]\nmetres_per_px: 0.001\nx_axis_degs: 0.0\n";
  for (const std::string& args : std::vector<std::string>{"--fps 10 --seed 3", "--fps 10 --roi 1,2,3", "--fps 10 --polarity grey",
                                  "--fps 10 --calibration " + p("cal.yaml"), "--fps 10 --method template"}) {
    const Outcome r = run("track " + p("f") + " " + args + " -o " + p("t.csv"));
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(p("t.csv")));
  }
  const Outcome r = run("track " + p("f") + " --fps 10 --calibration " + p("cal.yaml"));
  EXPECT_NE(r.err.find("x_axis_degs"), std::string::npos) << r.err;
}

// The real Photron recording (tests/data/photron-sample: a beam edge-on, sub-pixel motion) followed
// by --method template at the right end of the upper strip: every frame found, time at the
// effective 150 fps, and the motion stays sub-pixel (SOURCE.md: about 0.04 px standard deviation;
// bound 0.2 px, which a wrong match -- a jump along the strip -- would exceed by far).
TEST_F(TrackCli, RealPhotronSampleWithTheTemplateMethod) {
  const std::string cih = std::string(FLEXID_SOURCE_DIR) + "/tests/data/photron-sample/data_showcase.cih";
  const Outcome r = run("track " + cih + " --method template --seed 620,20 --patch 21 -o " + p("t.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("Save Step 100"), std::string::npos) << r.err;
  const auto rows = read_csv(p("t.csv"));
  ASSERT_EQ(rows.size(), 76u);
  EXPECT_NEAR(std::stod(rows[2][1]), 1.0 / 150.0, 1e-9);
  double su = 0, sv = 0, suu = 0, svv = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    ASSERT_NE(rows[i][2], "") << "frame " << i - 1 << " lost";
    EXPECT_GT(std::stod(rows[i][6]), 0.95);
    const double u = std::stod(rows[i][2]), v = std::stod(rows[i][3]);
    su += u, sv += v, suu += u * u, svv += v * v;
  }
  const double n = 75, sdu = std::sqrt(suu / n - su * su / n / n), sdv = std::sqrt(svv / n - sv * sv / n / n);
  std::printf("Photron sample: std u %.3f px, v %.3f px\n", sdu, sdv);
  EXPECT_LT(sdu, 0.2);
  EXPECT_LT(sdv, 0.2);
}

// calibrate on seven rendered board views, then track a target in the board's plane through the
// distorted camera: x_m, y_m within 1.5e-4 m (0.2 px at 7.5e-4 m/px: the corner-finder's ~0.1 px
// on the origin and axes plus the centre's 0.01 px) of the truth; the same calibration without its
// lens model is off by several pixels there (k1 = -0.18), which shows `track` undistorts.
TEST_F(TrackCli, CalibrateThenTrackUndistortsTheCentre) {
  const double square = 0.025;
  const test::BoardRenderer r({640, 480}, test::frames(3, 2));
  fs::create_directories(p("boards"));
  int i = 0;
  for (const auto& pose : test::board_poses(square)) cv::imwrite(p("boards/b" + std::to_string(i++) + ".png"), r.render(pose.first, pose.second, square));
  // The origin: the footage pixel of the board's first corner in the plane view (true camera).
  const auto plane = test::board_poses(square)[0];
  std::vector<cv::Point2d> o;
  cv::projectPoints(std::vector<cv::Point3d>{{0, 0, 0}}, plane.first, plane.second, test::kTrueK, test::kTrueDist, o);
  char origin[64];
  std::snprintf(origin, sizeof origin, "%.6f,%.6f", o[0].x, o[0].y);
  Outcome run_c = run("calibrate " + p("boards") + " --square-m 0.025 --board 9x6 --origin-px " + origin + " -o " + p("cal.yaml"));
  ASSERT_EQ(run_c.code, 0) << run_c.err;
  std::ifstream in(p("cal.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), planar_only;
  double scale = 0, angle = 0;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) {
    if (line.rfind("metres_per_px:", 0) == 0) scale = std::stod(line.substr(14));
    if (line.rfind("x_axis_deg:", 0) == 0) angle = std::stod(line.substr(11));
    if (line.rfind("camera_matrix", 0) != 0 && line.rfind("dist_coeffs", 0) != 0) planar_only += line + "\n";
  }
  EXPECT_NEAR(scale / (0.6 / 800.0), 1.0, 1e-3);
  std::ofstream(p("planar.yaml")) << planar_only;
  // Board corners may be listed from either end: then world x runs the other way (angle 180).
  const double flip = std::abs(angle) > 90 ? -1.0 : 1.0;
  // Four targets in the board's plane, spread over the field (3 to 5 px of distortion there).
  const std::vector<cv::Point2d> centres{{-0.05, -0.03}, {0.25, 0.17}, {0.05, 0.15}, {0.22, -0.02}};
  fs::create_directories(p("t"));
  cv::Mat frame(480, 640, CV_8U, cv::Scalar(120));
  for (const auto& c : centres) {
    const cv::Mat one = r.render_target(plane.first, plane.second, c, 0.006, 0.01);
    one.copyTo(frame, one != 120);  // each target where it is drawn (they do not overlap)
  }
  cv::imwrite(p("t/0.png"), frame);
  ASSERT_EQ(run("track " + p("t") + " --fps 1 --targets 4 --calibration " + p("cal.yaml") + " -o " + p("lens.csv")).code, 0);
  ASSERT_EQ(run("track " + p("t") + " --fps 1 --targets 4 --calibration " + p("planar.yaml") + " -o " + p("planar.csv")).code, 0);
  const auto lens = read_csv(p("lens.csv")), flat = read_csv(p("planar.csv"));
  ASSERT_EQ(lens.size(), 2u);
  ASSERT_EQ(lens[1].size(), 23u);  // four groups and repeated
  double worst_lens = 0, worst_flat = 0;
  for (const auto& c : centres) {
    // World: x along the board's first row, y up = against the board's row index.
    const cv::Point2d truth(flip * c.x, -flip * c.y);
    double best_lens = 1e9, best_flat = 1e9;  // the column group of this target (sorted by u)
    for (size_t g = 0; g < 4; ++g) {
      best_lens = std::min(best_lens, cv::norm(cv::Point2d(std::stod(lens[1][4 + 5 * g]), std::stod(lens[1][5 + 5 * g])) - truth));
      best_flat = std::min(best_flat, cv::norm(cv::Point2d(std::stod(flat[1][4 + 5 * g]), std::stod(flat[1][5 + 5 * g])) - truth));
    }
    worst_lens = std::max(worst_lens, best_lens);
    worst_flat = std::max(worst_flat, best_flat);
  }
  std::printf("world error with the lens model %.2e m, planar only %.2e m\n", worst_lens, worst_flat);
  EXPECT_LT(worst_lens, 1.5e-4);
  EXPECT_GT(worst_flat, 1e-3);
}

}  // namespace
}  // namespace flexid::tracker
