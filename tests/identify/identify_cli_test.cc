// flexid identify end to end: ID.json keys on a good track; bad input gives one line on stderr,
// exit code 2 and no output file.
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string err;
};

CliRun flexid(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(FLEXID_BINARY) + " " + args + " 2> " + err.string() + " > /dev/null";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

/// A TRACK.csv of a damped 4 Hz oscillation, frames [first_gap, first_gap + gap) not found.
void write_track(const fs::path& p, int n, double fs, long first_gap = -1, int gap = 0, const char* y_override = nullptr) {
  std::ofstream o(p);
  o << "frame,t_s,u_px,v_px,x_m,y_m,quality\n";
  for (int i = 0; i < n; ++i) {
    const double t = i / fs, w = 2 * M_PI * 4.0;
    const double y = -0.1 + 0.01 * std::exp(-0.01 * w * t) * std::cos(w * t);
    char line[200];
    if (i >= first_gap && i < first_gap + gap)
      std::snprintf(line, sizeof line, "%d,%.9f,,,,,0\n", i, t);
    else if (y_override && i == 5)
      std::snprintf(line, sizeof line, "%d,%.9f,,,0.4,%s,1\n", i, t, y_override);
    else
      std::snprintf(line, sizeof line, "%d,%.9f,,,0.4,%.9f,1\n", i, t, y);
    o << line;
  }
}

class IdentifyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(FLEXID_BINARY)) GTEST_SKIP() << "flexid not built";
    dir_ = fs::temp_directory_path() / ("flexid_identify_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  void expect_bad(const fs::path& track, const std::string& extra, const std::string& mention) {
    const fs::path out = dir_ / "id.json";
    fs::remove(out);
    const CliRun r = flexid("identify " + track.string() + " " + extra + " -o " + out.string(), dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  fs::path dir_;
};

TEST_F(IdentifyCli, WritesTheInterfaceKeys) {
  const fs::path trk = dir_ / "t.csv", out = dir_ / "id.json", exp = dir_ / "e.yaml";
  write_track(trk, 4000, 500.0, 1000, 5);
  std::ofstream(exp) << "beam:\n  length_m: 0.4\n  cross_section: {shape: circle, diameter_m: 0.001, "
                        "diameter_tolerance_m: 1.0e-5}\n  density_kg_m3: 7850\n  youngs_modulus_pa: 2.0e11\n"
                        "tip_body: {mass_kg: 0.005}\n";
  const CliRun r = flexid("identify " + trk.string() + " --experiment " + exp.string() + " -o " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["signal"], "y_m");
  EXPECT_EQ(j["samples"], 3995);
  EXPECT_NEAR(j["sample_rate_hz"].get<double>(), 500.0, 1e-9);
  ASSERT_GE(j["modes"].size(), 1u);
  // The track: e^{-0.01 w t} cos(w t), w = 2 pi 4 Hz, i.e. damped 4 Hz, sigma = 0.01 w, so
  // omega_n = w sqrt(1 + 1e-4) and zeta = 0.01 / sqrt(1 + 1e-4) (clean: tight tolerances; the
  // 9-digit CSV values limit them to ~1e-7).
  EXPECT_NEAR(j["modes"][0]["f_damped_hz"].get<double>(), 4.0, 1e-6);
  EXPECT_NEAR(j["modes"][0]["f_hz"].get<double>(), 4.0 * std::sqrt(1 + 1e-4), 1e-6);
  EXPECT_NEAR(j["modes"][0]["zeta"].get<double>(), 0.01 / std::sqrt(1 + 1e-4), 1e-6);
  EXPECT_NEAR(j["modes"][0]["omega_rad_s"].get<double>(), 2 * M_PI * j["modes"][0]["f_hz"].get<double>(), 1e-9);
  EXPECT_TRUE(j["modes"][0].contains("log_decrement"));
  EXPECT_TRUE(j["modes"][0].contains("zeta_std"));
  EXPECT_TRUE(j["modes"][0]["peak_decrement"].contains("per_cycle"));
  EXPECT_EQ(j["gaps"]["missing_frames"], 5);
  EXPECT_EQ(j["youngs_modulus_method"], "ancf_gravity_equilibrium");
  EXPECT_EQ(j["youngs_modulus_estimates"].size(), 3u);
  EXPECT_GT(j["youngs_modulus_estimates"][0]["std_from_geometry_pa"].get<double>(), 0.0);
  EXPECT_TRUE(j.contains("rayleigh"));
}

TEST_F(IdentifyCli, TheBudgetIsInIdJsonAndTheStdsAreItsTotals) {
  // The track of WritesTheInterfaceKeys with an experiment whose frame-rate tolerance is 1e-3: f1's
  // frame-rate component is then f1 1e-3 (a relative clock error scales every frequency), zeta's 0;
  // each *_std_* is the root-sum-square of its components; E's budget has every estimate's.
  const fs::path trk = dir_ / "t.csv", out = dir_ / "id.json", exp = dir_ / "e.yaml";
  write_track(trk, 4000, 500.0);
  std::ofstream(exp) << "beam:\n  length_m: 0.4\n  cross_section: {shape: circle, diameter_m: 0.001}\n"
                        "  density_kg_m3: 7850\n  youngs_modulus_pa: 2.0e11\ntip_body: {mass_kg: 0.005}\n"
                        "measurement: {frame_rate_tolerance: 1.0e-3}\n";
  const CliRun r = flexid("identify " + trk.string() + " --experiment " + exp.string() + " -o " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out));
  const auto& u = j["uncertainty"];
  ASSERT_TRUE(u.contains("modes[0].f_hz") && u.contains("modes[0].zeta") && u.contains("youngs_modulus_pa")) << u.dump();
  auto component = [&](const std::string& p, const std::string& name) {
    for (const auto& c : u[p]["components"])
      if (c["name"] == name) return c["std"].get<double>();
    return -1.0;
  };
  const double f1 = j["modes"][0]["f_hz"].get<double>();
  EXPECT_NEAR(component("modes[0].f_hz", "frame_rate"), 1e-3 * f1, 1e-12);
  EXPECT_EQ(component("modes[0].zeta", "frame_rate"), 0.0);
  EXPECT_GT(component("modes[0].f_hz", "statistical"), 0.0);
  EXPECT_GE(component("modes[0].f_hz", "amplitude"), 0.0);  // the experiment's release was simulated
  for (const std::string p : {"modes[0].f_hz", "modes[0].zeta", "youngs_modulus_pa"}) {
    double v = 0;
    for (const auto& c : u[p]["components"]) v += std::pow(c["std"].get<double>(), 2);
    EXPECT_NEAR(u[p]["total"].get<double>(), std::sqrt(v), 1e-12 * std::sqrt(v)) << p;
  }
  EXPECT_DOUBLE_EQ(j["modes"][0]["f_std_hz"].get<double>(), u["modes[0].f_hz"]["total"].get<double>());
  EXPECT_DOUBLE_EQ(j["modes"][0]["zeta_std"].get<double>(), u["modes[0].zeta"]["total"].get<double>());
  EXPECT_DOUBLE_EQ(j["youngs_modulus_std_pa"].get<double>(), u["youngs_modulus_pa"]["total"].get<double>());
  // E ~ f^2 (times a gravity factor): the frame rate's share of E is about 2e-3 E.
  EXPECT_NEAR(component("youngs_modulus_pa", "frame_rate") / j["youngs_modulus_pa"].get<double>(), 2e-3, 4e-4);
  for (const auto& e : j["youngs_modulus_estimates"]) {
    EXPECT_DOUBLE_EQ(e["std_pa"].get<double>(), e["uncertainty"]["total"].get<double>()) << e["method"];
    bool formula = false;
    for (const auto& c : e["uncertainty"]["components"]) formula |= c["name"] == "formula";
    EXPECT_EQ(formula, e["method"] != "ancf_gravity_equilibrium") << e["method"];
  }
  EXPECT_FALSE(j["uncertainty_method"]["not_included"].empty());
}

// A 2-element beam: its gravity-aware E moves more from 2 to 4 elements than its statistical
// uncertainty (the track's f1 is known to ~1e-5), so ID.json warns and names a finer mesh; the
// discretisation component is in the best estimate's budget either way.
TEST_F(IdentifyCli, ACoarseMeshIsWarnedAboutWithAFinerOne) {
  const fs::path trk = dir_ / "t.csv", out = dir_ / "id.json", exp = dir_ / "e.yaml";
  write_track(trk, 4000, 500.0);
  std::ofstream(exp) << "beam:\n  length_m: 0.4\n  cross_section: {shape: circle, diameter_m: 0.001}\n"
                        "  density_kg_m3: 7850\n  youngs_modulus_pa: 2.0e11\n  elements: 2\ntip_body: {mass_kg: 0.005}\n";
  const CliRun r = flexid("identify " + trk.string() + " --experiment " + exp.string() + " -o " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out));
  std::string text;
  for (const auto& w : j["warnings"])
    if (w["code"] == "discretisation") text = w["text"].get<std::string>();
  ASSERT_FALSE(text.empty()) << j["warnings"].dump();
  const size_t at = text.find("a mesh of about ");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_GE(std::stoi(text.substr(at + 16)), 4) << text;
  EXPECT_NE(r.err.find("discretisation"), std::string::npos) << r.err;
}

TEST_F(IdentifyCli, BadInput) {
  const fs::path trk = dir_ / "t.csv";
  // No valid samples: every frame lost.
  write_track(trk, 100, 500.0, 0, 100);
  expect_bad(trk, "", "no valid samples");
  // Too short for an oscillation: 0.2 s of a 4 Hz signal.
  write_track(trk, 100, 500.0);
  expect_bad(trk, "", "no oscillation");
  // A NaN written out.
  write_track(trk, 4000, 500.0, -1, 0, "nan");
  expect_bad(trk, "", trk.string());
  // A missing column.
  write_track(trk, 4000, 500.0);
  expect_bad(trk, "--signal z_m", "z_m");
  // A missing file.
  expect_bad(dir_ / "none.csv", "", "none.csv");
}

}  // namespace
