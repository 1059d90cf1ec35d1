// The plate from footage to report through one perspective camera: flexid synth renders the paper's
// plate (videos/plate/truth.yaml) through videos/plate/calibration.yaml, flexid run tracks, identifies
// and fits it in the camera's pixels, and the report carries the plate's figures.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli_fixture.h"

namespace {

namespace fs = std::filesystem;

using flexid::testing::slurp;

bool sanitized() { return std::getenv("FLEXID_SANITIZED") != nullptr; }

class PlateRun : public flexid::testing::CliTest {
 protected:
  PlateRun() : CliTest("flexid_plate_run") {}
  int flexid(const std::string& args) { return run_to_err(args); }
  // The sample's truth with a shorter duration.
  fs::path truth(double duration_s) {
    return flexid::testing::with_duration(sample_ / "truth.yaml", duration_s, dir_ / "truth.yaml");
  }
  std::string synth(double duration_s, int subframes) {
    std::ostringstream s;
    s << "synth " << truth(duration_s) << " --calibration " << sample_ / "calibration.yaml" << " -o "
      << dir_ / "plate.avi" << " --truth " << dir_ / "truth.csv" << " --fps 100 --read-noise 0.006 --seed 5"
      << " --subframes " << subframes << " --tip-length-m 0.03 --tip-height-m 0.02 --tip-depth-m 0.03";
    return s.str();
  }
  const fs::path sample_ = fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate";
};

// Truth E = 200 GPa, alpha = 0.05 1/s; the run starts from experiment.yaml's 190 GPa and alpha 0. The
// bars are E within 0.5 % and alpha within 10 % (the fit sees MJPG footage of a target that the
// camera sees obliquely, an ellipse whose centroid is off the projected centre by ~0.1 px; it
// measured E +0.03 %, alpha -3 % on 2.5 s).
TEST_F(PlateRun, SynthThenRunRecoversTheTruthThroughOneCamera) {
  if (sanitized()) GTEST_SKIP() << "a whole rendered, tracked and fitted plate clip: Release only";
  ASSERT_EQ(flexid(synth(2.5, 2)), 0) << slurp(dir_ / "err.txt");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(flexid("run " + (dir_ / "plate.avi").string() + " --experiment " + (sample_ / "experiment.yaml").string() +
                   " --calibration " + (sample_ / "calibration.yaml").string() + " --out " + out.string()),
            0)
      << slurp(dir_ / "err.txt");
  const nlohmann::json fit = nlohmann::json::parse(slurp(out / "fit.json"));
  EXPECT_EQ(fit["model"], "plate");
  EXPECT_EQ(fit["observation"], "camera");
  EXPECT_NEAR(fit["youngs_modulus_pa"].get<double>(), 2.0e11, 0.005 * 2.0e11);
  EXPECT_NEAR(fit["alpha_per_s"].get<double>(), 0.05, 0.1 * 0.05);
  // The whole budget of a camera fit: the structure's inputs and the refined mesh are in it, the
  // camera's intrinsics and pose (at their defaults), and the truth lies within 2 sigma_total.
  const nlohmann::json& u = fit["uncertainty"]["youngs_modulus_pa"];
  std::set<std::string> names;
  for (const auto& c : u["components"]) names.insert(c["name"].get<std::string>());
  for (const char* n : {"statistical", "discretisation", "thickness_m", "width_m", "density_kg_m3", "frame_rate",
                        "focal_length", "principal_point_u_px", "camera_position_z_m", "camera_angle_x_rad"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_EQ(fit["uncertainty_method"]["not_included"].dump().find("camera"), std::string::npos);
  EXPECT_LE(std::abs(fit["youngs_modulus_pa"].get<double>() - 2.0e11), 2 * fit["youngs_modulus_std_pa"].get<double>());
  EXPECT_LE(std::abs(fit["alpha_per_s"].get<double>() - 0.05), 2 * fit["alpha_std_per_s"].get<double>());
  EXPECT_TRUE(fit["converged"].get<bool>());
  // The trace has the plate's z and the camera's pixels; the fitted pixels lie on the tracked ones
  // (rms below 0.3 px: MJPG and the oblique target's centroid, against ~20 px of motion).
  std::ifstream trace(out / "trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header, "t_s,x_m,y_m,x_fit_m,y_fit_m,z_m,z_fit_m,u_px,v_px,u_fit_px,v_fit_px");
  double ss = 0;
  int rows = 0;
  for (std::string line; std::getline(trace, line); ++rows) {
    std::vector<double> c;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) c.push_back(cell.empty() ? NAN : std::stod(cell));
    ss += std::pow(c[7] - c[9], 2) + std::pow(c[8] - c[10], 2);
    EXPECT_NEAR(c[6], 0.102, 2e-3);  // the fitted marker is the near corner
    // The camera measured pixels: no world coordinates are claimed as measured.
    EXPECT_TRUE(std::isnan(c[1]) && std::isnan(c[2]) && std::isnan(c[5]));
  }
  EXPECT_GT(rows, 200);
  EXPECT_LT(std::sqrt(ss / rows), 0.3);
  // The report has the plate's figures (the paper's Figs. 10, 11: the tip path in space, x, y, z over
  // time) and the measured-vs-fitted pixels, each with its PNG.
  const std::string html = slurp(out / "report.html");
  for (const char* id : {"fig-plate-space", "fig-plate-time", "fig-pixels"})
    EXPECT_NE(html.find(id), std::string::npos) << id;
  for (const char* png : {"fig10_plate_space.png", "fig11_plate_time.png", "fig_pixels.png"})
    EXPECT_TRUE(fs::exists(out / "figures" / png)) << png;
}

// The target in the rendered frames sits where the truth says: the tracker's centres against the
// exposure-averaged projected centre, RMS below 0.3 px (the oblique target's image is an ellipse
// whose centroid is not the image of the disk's centre; MJPG; read noise 0.6 %).
TEST_F(PlateRun, TrackedTargetIsAtTheProjectedTruth) {
  ASSERT_EQ(flexid(synth(sanitized() ? 0.1 : 0.5, 1)), 0) << slurp(dir_ / "err.txt");
  ASSERT_EQ(flexid("track " + (dir_ / "plate.avi").string() + " --calibration " +
                   (sample_ / "calibration.yaml").string() + " -o " + (dir_ / "track.csv").string()),
            0)
      << slurp(dir_ / "err.txt");
  std::ifstream t(dir_ / "track.csv"), u(dir_ / "truth.csv");
  std::string a, b;
  std::getline(t, a);
  std::getline(u, b);
  EXPECT_EQ(b, "frame,t_s,u_px,v_px,x_m,y_m,z_m");
  double ss = 0;
  int n = 0;
  while (std::getline(t, a) && std::getline(u, b)) {
    double ut, vt, ur, vr;
    ASSERT_EQ(std::sscanf(a.c_str(), "%*d,%*f,%lf,%lf", &ut, &vt), 2) << a;
    ASSERT_EQ(std::sscanf(b.c_str(), "%*d,%*f,%lf,%lf", &ur, &vr), 2) << b;
    ss += (ut - ur) * (ut - ur) + (vt - vr) * (vt - vr);
    ++n;
  }
  ASSERT_GT(n, 5);
  EXPECT_LT(std::sqrt(ss / n), 0.3);
}

// `flexid demo --plate`: the whole workflow on the bundled 5 s clip (MJPG, 640 x 480, 100 fps), E and
// alpha against its truth.yaml with the bars above (measured: E +0.025 %, alpha -3.4 %).
TEST_F(PlateRun, DemoPlateRecoversTheBundledTruth) {
  if (sanitized()) GTEST_SKIP() << "a whole tracked and fitted plate clip: Release only";
  const fs::path out = dir_ / "demo";
  ASSERT_EQ(flexid("demo --plate --uncertainty quick --out " + out.string() + " >" + (dir_ / "stdout.txt").string()), 0)
      << slurp(dir_ / "err.txt");
  const nlohmann::json fit = nlohmann::json::parse(slurp(out / "fit.json"));
  EXPECT_NEAR(fit["youngs_modulus_pa"].get<double>(), 2.0e11, 0.005 * 2.0e11);
  EXPECT_NEAR(fit["alpha_per_s"].get<double>(), 0.05, 0.1 * 0.05);
  const std::string summary = slurp(dir_ / "stdout.txt");
  EXPECT_NE(summary.find("plate.avi"), std::string::npos) << summary;
  EXPECT_NE(summary.find("report:"), std::string::npos) << summary;
}

TEST(PlateDemo, TheBundledPlateSampleIsThere) {
  const fs::path s = fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate";
  for (const char* f : {"plate.avi", "truth.yaml", "experiment.yaml", "calibration.yaml", "truth.csv"})
    EXPECT_TRUE(fs::exists(s / f)) << f;
  EXPECT_LT(fs::file_size(s / "plate.avi"), 5u * 1024 * 1024);  // the bundled sample stays small
}

}  // namespace
