// Two cameras from footage to report: flexid synth renders the paper's plate (videos/plate_stereo/
// truth.yaml) through both cameras of videos/plate_stereo/calibration.yaml, flexid track
// triangulates the pair and the 3D target is compared with the synth's exact truth; flexid run fits
// the pair's 3D path; flexid demo --plate --stereo runs the bundled pair.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli_fixture.h"

namespace {

namespace fs = std::filesystem;

using flexid::testing::read_csv;
using flexid::testing::slurp;

bool sanitized() { return std::getenv("FLEXID_SANITIZED") != nullptr; }

// A CSV's columns by header name (empty cells NaN).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  size_t col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double at(size_t row, const std::string& name) const { return rows.at(row).at(col(name)); }
};

Table read_table(const fs::path& p) {
  const auto cells = read_csv(p.string());
  Table t;
  if (cells.empty()) return t;
  t.header = cells[0];
  for (size_t i = 1; i < cells.size(); ++i) {
    std::vector<double> r;
    for (const std::string& c : cells[i]) r.push_back(c.empty() ? NAN : std::stod(c));
    t.rows.push_back(r);
  }
  return t;
}

class StereoRun : public flexid::testing::CliTest {
 protected:
  StereoRun() : CliTest("flexid_stereo_run") {}
  int flexid(const std::string& args) { return run_to_err(args); }
  // The sample's truth with a shorter duration.
  fs::path truth(double duration_s) {
    return flexid::testing::with_duration(sample_ / "truth.yaml", duration_s, dir_ / "truth.yaml");
  }
  std::string synth(double duration_s, int subframes) {
    std::ostringstream s;
    s << "synth " << truth(duration_s) << " --calibration " << calibration() << " -o " << dir_ / "left.avi" << " "
      << dir_ / "right.avi" << " --truth " << dir_ / "truth.csv" << " --fps 100 --read-noise 0.006 --seed 5"
      << " --subframes " << subframes << " --tip-length-m 0.03 --tip-height-m 0.02 --tip-depth-m 0.03 -q";
    return s.str();
  }
  std::string pair() const { return (dir_ / "left.avi").string() + " " + (dir_ / "right.avi").string(); }
  std::string calibration() const { return (sample_ / "calibration.yaml").string(); }
  const fs::path sample_ = fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate_stereo";
};

// The RMS over the frames of the distance between the track's and the truth's columns.
double rms(const Table& track, const Table& truth, const std::vector<std::pair<std::string, std::string>>& cols) {
  double ss = 0;
  for (size_t i = 0; i < track.rows.size(); ++i)
    for (const auto& [a, b] : cols) ss += std::pow(track.at(i, a) - truth.at(i, b), 2);
  return std::sqrt(ss / static_cast<double>(track.rows.size()));
}

// The synth's truth is the exposure-averaged target centre in the world and its projection in each
// camera. Tracked pixels: within 0.3 px RMS of the truth in each view (the one-camera plate test's
// bar: MJPG, read noise 0.6 %, the oblique disk's centroid). 3D: within 0.3 mm RMS. At 1 m a pixel is
// 0.8 mm across the line of sight; along it the pair's baseline (0.67 m) amplifies a pixel error by
// about 1 m / 0.67 m, so view errors of 0.1-0.15 px make ~0.15 mm (measured on 0.5 s: 0.14 mm RMS,
// camera 1 0.12 px, camera 2 0.03 px; z, the depth, carries most of it); the bar is twice that.
TEST_F(StereoRun, SynthPairTracksToTheTruthIn3D) {
  ASSERT_EQ(flexid(synth(sanitized() ? 0.1 : 0.5, 2)), 0) << slurp(dir_ / "err.txt");
  ASSERT_EQ(flexid("track " + pair() + " --calibration " + calibration() + " --target-diameter-m 0.020 -o " +
                   (dir_ / "track.csv").string()),
            0)
      << slurp(dir_ / "err.txt");
  const Table track = read_table(dir_ / "track.csv"), truth = read_table(dir_ / "truth.csv");
  const std::vector<std::string> header = {"frame", "t_s", "u_px", "v_px", "x_m", "y_m", "z_m", "u2_px", "v2_px"};
  EXPECT_EQ(truth.header, header);
  ASSERT_EQ(track.rows.size(), truth.rows.size());
  ASSERT_GE(track.rows.size(), 10u);
  for (size_t i = 0; i < track.rows.size(); ++i) ASSERT_GT(track.at(i, "quality"), 0.0) << "frame " << i;
  EXPECT_LT(rms(track, truth, {{"u_px", "u_px"}, {"v_px", "v_px"}}), 0.3);
  EXPECT_LT(rms(track, truth, {{"u2_px", "u2_px"}, {"v2_px", "v2_px"}}), 0.3);
  EXPECT_LT(rms(track, truth, {{"x_m", "x_m"}, {"y_m", "y_m"}, {"z_m", "z_m"}}), 0.3e-3);
  // The two views' noise is not the same: the cameras' pictures differ beyond their geometry.
  EXPECT_NE(slurp(dir_ / "left.avi"), slurp(dir_ / "right.avi"));
}

// Camera 2's noise is its own stream: through two identical cameras the noise-free frames are the
// same bytes, the noisy ones are not; and the same seed gives the same pair again.
TEST_F(StereoRun, SecondViewHasItsOwnNoise) {
  std::string text = slurp(calibration());
  const size_t right = text.find("  - name: right");
  ASSERT_NE(right, std::string::npos);
  const std::string left = text.substr(text.find("  - name: left"), right - text.find("  - name: left"));
  std::ofstream(dir_ / "twins.yaml") << "cameras:\n" << left << left;
  auto render = [&](const std::string& a, const std::string& b, const std::string& noise) {
    return flexid("synth " + truth(0.02).string() + " --calibration " + (dir_ / "twins.yaml").string() + " -o " +
                  (dir_ / a).string() + "/ " + (dir_ / b).string() + "/ --fps 100 --duration-s 0.01 --supersample 1 " +
                  "--subframes 1 --read-noise " + noise + " -q");
  };
  const std::string frame = "frame_000000.png";
  ASSERT_EQ(render("a", "b", "0"), 0) << slurp(dir_ / "err.txt");
  EXPECT_EQ(slurp(dir_ / "a" / frame), slurp(dir_ / "b" / frame));
  ASSERT_EQ(render("c", "d", "0.01"), 0) << slurp(dir_ / "err.txt");
  EXPECT_NE(slurp(dir_ / "c" / frame), slurp(dir_ / "d" / frame));
  ASSERT_EQ(render("e", "f", "0.01"), 0) << slurp(dir_ / "err.txt");
  EXPECT_EQ(slurp(dir_ / "c" / frame), slurp(dir_ / "e" / frame));
  EXPECT_EQ(slurp(dir_ / "d" / frame), slurp(dir_ / "f" / frame));
}

// The paper's plate from stereo footage: run LEFT RIGHT tracks both views, triangulates, identifies
// and fits the 3D path. Truth E = 200 GPa, alpha = 0.05 1/s (truth.yaml, what synth rendered); the run
// starts from experiment.yaml's 190 GPa and alpha 0. The bars are the task's: E within 0.5 %, alpha
// within 10 % (measured on 2.5 s: E -0.0006 %, alpha +0.46 %; the fit's total std 0.46 % and 2.2 %).
TEST_F(StereoRun, RunPairRecoversThePlateIn3D) {
  if (sanitized()) GTEST_SKIP() << "a whole rendered, tracked and fitted stereo plate clip: Release only";
  ASSERT_EQ(flexid(synth(2.5, 2)), 0) << slurp(dir_ / "err.txt");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(flexid("run " + pair() + " --experiment " + (sample_ / "experiment.yaml").string() + " --calibration " +
                   calibration() + " --target-diameter-m 0.020 --uncertainty quick --out " + out.string()),
            0)
      << slurp(dir_ / "err.txt");
  const nlohmann::json fit = nlohmann::json::parse(slurp(out / "fit.json"));
  EXPECT_EQ(fit["model"], "plate");
  EXPECT_EQ(fit["observation"], "world");  // the triangulated path, not one camera's pixels
  EXPECT_NEAR(fit["youngs_modulus_pa"].get<double>(), 2.0e11, 0.005 * 2.0e11);
  EXPECT_NEAR(fit["alpha_per_s"].get<double>(), 0.05, 0.1 * 0.05);
  EXPECT_TRUE(fit["converged"].get<bool>());
  // The trace compares x, y and z measured with fitted: the fit within 0.3 mm RMS of the track in
  // 3D (the track's own error against the truth, above).
  const Table trace = read_table(out / "trace.csv");
  const std::vector<std::string> header = {"t_s", "x_m", "y_m", "x_fit_m", "y_fit_m", "z_m", "z_fit_m"};
  EXPECT_EQ(trace.header, header);
  ASSERT_GT(trace.rows.size(), 200u);
  EXPECT_LT(rms(trace, trace, {{"x_m", "x_fit_m"}, {"y_m", "y_fit_m"}, {"z_m", "z_fit_m"}}), 0.3e-3);
  // The report: x, y, z over time and the path in space (paper Figs. 10, 11, 15), the reprojection
  // error over time, the pair's baseline (0.669 m: scripts/plate_stereo_cameras.py) and both videos.
  const std::string html = slurp(out / "report.html");
  for (const char* id : {"fig-plate-time", "fig-plate-space", "fig-reprojection"}) EXPECT_NE(html.find(id), std::string::npos) << id;
  for (const char* png : {"fig10_plate_space.png", "fig11_plate_time.png", "fig_reprojection.png"})
    EXPECT_TRUE(fs::exists(out / "figures" / png)) << png;
  EXPECT_NE(html.find("stereo baseline (camera centres' distance)</td><td>0.669"), std::string::npos);
  EXPECT_NE(html.find("right.avi"), std::string::npos);
  const Table track = read_table(out / "track.csv");
  EXPECT_LT(track.at(0, "reprojection_px"), 0.1);
}

// The beam through two cameras falls out of the same path: videos/small_release's wire (truth E 200
// GPa, alpha 0.2 1/s) rendered through tests/data/stereo_beam/calibration.yaml (the plate's pair
// 0.8 m from the beam's tip region), run LEFT RIGHT fits x, y of the triangulated path. Bars as for
// the plate: E within 0.5 %, alpha within 10 % (measured on 1 s: E -0.001 %, alpha +0.6 %). The
// truth's z is the beam's plane, exactly 0.
TEST_F(StereoRun, RunPairFitsTheBeamToo) {
  if (sanitized()) GTEST_SKIP() << "a whole rendered, tracked and fitted stereo beam clip: Release only";
  const fs::path beam = fs::path(FLEXID_SOURCE_DIR) / "videos" / "small_release";
  const std::string cal = (fs::path(FLEXID_SOURCE_DIR) / "tests" / "data" / "stereo_beam" / "calibration.yaml").string();
  std::string text = slurp(beam / "truth.yaml");
  text.replace(text.find("duration_s: 5.0"), 15, "duration_s: 1.0");
  std::ofstream(dir_ / "beam.yaml") << text;
  ASSERT_EQ(flexid("synth " + (dir_ / "beam.yaml").string() + " --calibration " + cal + " -o " + pair() + " --truth " +
                   (dir_ / "truth.csv").string() + " --fps 200 --read-noise 0.006 --subframes 2 --target-diameter-m 0.025 "
                   "--tip-length-m 0.006 --tip-height-m 0.006 -q"),
            0)
      << slurp(dir_ / "err.txt");
  const Table truth = read_table(dir_ / "truth.csv");
  ASSERT_EQ(truth.rows.size(), 200u);
  for (size_t i = 0; i < truth.rows.size(); ++i) ASSERT_EQ(truth.at(i, "z_m"), 0.0) << "frame " << i;
  const fs::path out = dir_ / "out";
  ASSERT_EQ(flexid("run " + pair() + " --experiment " + (beam / "experiment.yaml").string() + " --calibration " + cal +
                   " --target-diameter-m 0.025 --uncertainty quick --out " + out.string()),
            0)
      << slurp(dir_ / "err.txt");
  const nlohmann::json fit = nlohmann::json::parse(slurp(out / "fit.json"));
  EXPECT_EQ(fit["model"], "beam");
  EXPECT_EQ(fit["observation"], "world");
  EXPECT_NEAR(fit["youngs_modulus_pa"].get<double>(), 2.0e11, 0.005 * 2.0e11);
  EXPECT_NEAR(fit["alpha_per_s"].get<double>(), 0.2, 0.1 * 0.2);
  const std::vector<std::string> header = {"t_s", "x_m", "y_m", "x_fit_m", "y_fit_m"};
  EXPECT_EQ(read_table(out / "trace.csv").header, header);
  EXPECT_NE(slurp(out / "report.html").find("fig-reprojection"), std::string::npos);
}

// `flexid demo --plate --stereo`: the whole workflow on the bundled pair (5 s, 2 x 500 MJPG frames of
// 640 x 480), E and alpha against its truth.yaml with the bars above.
TEST_F(StereoRun, DemoPlateStereoRecoversTheBundledTruth) {
  if (sanitized()) GTEST_SKIP() << "a whole tracked and fitted stereo plate clip: Release only";
  const fs::path out = dir_ / "demo";
  ASSERT_EQ(flexid("demo --plate --stereo --uncertainty quick --out " + out.string() + " >" + (dir_ / "stdout.txt").string()), 0)
      << slurp(dir_ / "err.txt");
  const nlohmann::json fit = nlohmann::json::parse(slurp(out / "fit.json"));
  EXPECT_EQ(fit["observation"], "world");
  EXPECT_NEAR(fit["youngs_modulus_pa"].get<double>(), 2.0e11, 0.005 * 2.0e11);
  EXPECT_NEAR(fit["alpha_per_s"].get<double>(), 0.05, 0.1 * 0.05);
  const Table track = read_table(out / "track.csv");
  EXPECT_EQ(track.rows.size(), 500u);
  EXPECT_TRUE(std::isfinite(track.at(0, "z_m")));
  for (const char* f : {"report.html", "identify.json", "trace.csv", "figures/fig_reprojection.png", "figures/fig11_plate_time.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string summary = slurp(dir_ / "stdout.txt");
  EXPECT_NE(summary.find("left.avi + right.avi"), std::string::npos) << summary;
  EXPECT_NE(summary.find("report:"), std::string::npos) << summary;
}

TEST_F(StereoRun, DemoStereoIsThePlates) {
  EXPECT_EQ(flexid("demo --stereo --out " + (dir_ / "demo").string()), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("--stereo: the bundled stereo sample is the plate's"), std::string::npos)
      << slurp(dir_ / "err.txt");
  EXPECT_FALSE(fs::exists(dir_ / "demo"));
}

TEST(StereoDemo, TheBundledStereoSampleIsThere) {
  const fs::path s = fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate_stereo";
  for (const char* f : {"left.avi", "right.avi", "truth.yaml", "experiment.yaml", "calibration.yaml", "truth.csv"})
    EXPECT_TRUE(fs::exists(s / f)) << f;
  for (const char* f : {"left.avi", "right.avi"}) EXPECT_LT(fs::file_size(s / f), 5u * 1024 * 1024) << f;  // each clip stays small
}

}  // namespace
