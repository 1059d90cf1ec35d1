// flexid synth, end to end through the binary: the same input gives the same bytes, the truth file
// follows the calibration formula of interface.md and the straight start, and the target drawn in
// the frames sits where the truth says.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class Synth : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flexid_synth_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // 0.4 m at 2.5 mm/px: 160 px; the clamp at (20, 30).
    std::ofstream(dir_ / "exp.yaml") << R"(beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.002}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  elements: 4
tip_body:
  mass_kg: 0.005
gravity_m_s2: 9.81
simulation: {duration_s: 0.2, step_s: 1.0e-3}
)";
    std::ofstream(dir_ / "cal.yaml") << "origin_px: [20.0, 30.0]\nmetres_per_px: 2.5e-3\nx_axis_deg: 0.0\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  Result synth(const std::string& out, const std::string& extra = "") {
    const std::string err = (dir_ / "err.txt").string();
    const std::string cmd = std::string(FLEXID_BINARY) + " synth " + (dir_ / "exp.yaml").string() + " --calibration " +
                            (dir_ / "cal.yaml").string() + " -o " + out +
                            " --fps 100 --width 200 --height 100 " + extra + " 2>" + err;
    const int status = std::system(cmd.c_str());
    return {WEXITSTATUS(status), slurp(err)};
  }
  fs::path dir_;
};

std::vector<std::vector<double>> read_truth(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,t_s,u_px,v_px,x_m,y_m");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

TEST_F(Synth, SameInputSameBytes) {
  for (const std::string ext : {".avi", ".mp4", "/"}) {
    const std::string a = (dir_ / ("a" + ext)).string(), b = (dir_ / ("b" + ext)).string();
    ASSERT_EQ(synth(a, "--truth " + (dir_ / "ta.csv").string()).code, 0) << ext;
    ASSERT_EQ(synth(b, "--truth " + (dir_ / "tb.csv").string()).code, 0) << ext;
    if (ext == "/") {
      int n = 0;
      for (const auto& e : fs::directory_iterator(a)) {
        EXPECT_EQ(slurp(e.path()), slurp(fs::path(b) / e.path().filename())) << e.path();
        ++n;
      }
      EXPECT_EQ(n, 20 + 1);  // 0.2 s at 100 fps less half an exposure: frames 0..19, and `fps`
    } else {
      EXPECT_GT(fs::file_size(a), 1000u) << ext;
      EXPECT_EQ(slurp(a), slurp(b)) << ext;
    }
    EXPECT_EQ(slurp(dir_ / "ta.csv"), slurp(dir_ / "tb.csv"));
  }
  // Another seed: other noise.
  ASSERT_EQ(synth((dir_ / "c/").string(), "--seed 9").code, 0);
  EXPECT_NE(slurp(dir_ / "a" / "frame_000005.png"), slurp(dir_ / "c" / "frame_000005.png"));
}

TEST_F(Synth, TruthFollowsTheCalibrationAndTheStraightStart) {
  ASSERT_EQ(synth((dir_ / "v/").string(), "--read-noise 0 --truth " + (dir_ / "t.csv").string()).code, 0);
  const auto rows = read_truth(dir_ / "t.csv");
  ASSERT_EQ(rows.size(), 20u);
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    EXPECT_EQ(r[0], static_cast<double>(k));
    EXPECT_NEAR(r[1], k / 100.0, 1e-9);
    // interface.md: u = u0 + x / s, v = v0 - y / s (x axis along +u). 1e-5 px: the file's 6 decimals.
    EXPECT_NEAR(r[2], 20.0 + r[4] / 2.5e-3, 1e-5);
    EXPECT_NEAR(r[3], 30.0 - r[5] / 2.5e-3, 1e-5);
  }
  // Frame 0: the beam is held straight until t = 0, so the target is at the tip (L, 0) but for the
  // first 2.5 ms after release (half the exposure): a fall of order g t^2 / 2 ~ 3e-5 m, 0.01 px.
  EXPECT_NEAR(rows[0][4], 0.4, 1e-6);
  EXPECT_NEAR(rows[0][5], 0.0, 2.5e-5);
  EXPECT_NEAR(rows[0][2], 180.0, 0.01);
  // And it swings down: twice the static deflection F L^3 / (3 E I) ~ 2 x 6.7 mm at the bottom.
  double lowest = 0.0;
  for (const auto& r : rows) lowest = std::min(lowest, r[5]);
  EXPECT_LT(lowest, -0.008);
}

// The light disk's centroid in the written frames against the truth: 0.05 px, the 8-bit
// quantisation and the thresholded weight's error on a 6.4 px radius disk, blurred or not.
TEST_F(Synth, TargetInTheFramesIsAtTheTruth) {
  ASSERT_EQ(synth((dir_ / "v/").string(), "--read-noise 0 --truth " + (dir_ / "t.csv").string()).code, 0);
  const auto rows = read_truth(dir_ / "t.csv");
  for (int k : {0, 10, 19}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    const cv::Mat img = cv::imread((dir_ / "v" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty());
    const double u0 = rows[static_cast<size_t>(k)][2], v0 = rows[static_cast<size_t>(k)][3];
    double s = 0, su = 0, sv = 0;
    for (int y = static_cast<int>(v0) - 12; y <= static_cast<int>(v0) + 12; ++y)
      for (int x = static_cast<int>(u0) - 12; x <= static_cast<int>(u0) + 12; ++x) {
        if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
        const double w = std::max(0.0, img.at<uint8_t>(y, x) - 200.0);  // the light disk is 242
        s += w;
        su += w * x;
        sv += w * y;
      }
    ASSERT_GT(s, 0.0);
    EXPECT_NEAR(su / s, u0, 0.05) << "frame " << k;
    EXPECT_NEAR(sv / s, v0, 0.05) << "frame " << k;
  }
}

TEST_F(Synth, BadInputIsOneLineAndNoFile) {
  const Result r = synth((dir_ / "x.webm").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("x.webm"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.webm"));
  const Result d = synth((dir_ / "y.avi").string(), "--bit-depth 16");
  EXPECT_EQ(d.code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "y.avi"));
  std::ofstream(dir_ / "cal.yaml") << "origin_px: [20.0, 30.0]\nmetres_per_pix: 2.5e-3\n";
  const Result c = synth((dir_ / "z.avi").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("cal.yaml"), std::string::npos) << c.err;
}

}  // namespace
