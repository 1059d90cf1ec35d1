// flexid fit / identify on a plate experiment through the binary: a TRACK.csv with a z_m column
// (a 3D source), FIT.json with E against the truth that made the track, the 3D trace, a bad z_m cell
// as a one-line exit-2 error with no output, and identify --signal z_m / y_m with --experiment plate.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../cli_fixture.h"
#include "fit_test_util.h"
#include "plate_test_util.h"

namespace flexid::identify {
namespace {

using Result = flexid::testing::Outcome;

// The paper's plate as plate_test_util's paper_plate(2, 1), but E = 230 GPa (+15 %) and alpha = 0 as
// the fit's start.
const char* kPlate = R"(plate:
  length_m: 0.400
  width_m: 0.204
  thickness_m: 0.0004
  density_kg_m3: 7850
  youngs_modulus_pa: 2.3e11
  poisson_ratio: 0.3
  mesh: [2, 1]
tip_body: {mass_kg: 0.400}
gravity_m_s2: 9.81
damping: {alpha_per_s: 0.0}
initial: {shape: static_tip_force, tip_force_n: [0.0, -0.5, 0.05]}
simulation: {duration_s: 1.0, step_s: 2.0e-3}
)";

class PlateFitCli : public flexid::testing::CliTest {
 protected:
  PlateFitCli() : CliTest("flexid_plate_fit_cli") {}
  std::string path(const std::string& name) const { return p(name); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  // TRACK.csv with z_m; every 10th frame lost (quality 0, empty cells); frame bad_z (if >= 0) has
  // its z_m cell written as the text NaN.
  std::string track_csv(const MeasuredPath& m, const std::string& name, long bad_z = -1) {
    std::ostringstream s;
    s << "frame,t_s,u_px,v_px,x_m,y_m,z_m,quality\n";
    s.precision(12);
    for (size_t k = 0; k < m.size(); ++k) {
      if (k % 10 == 5)
        s << k << "," << m.t_s[k] << ",,,,,,0\n";
      else if (static_cast<long>(k) == bad_z)
        s << k << "," << m.t_s[k] << ",0,0," << m.x_m[k] << "," << m.y_m[k] << ",NaN,0.9\n";
      else
        s << k << "," << m.t_s[k] << ",0,0," << m.x_m[k] << "," << m.y_m[k] << "," << m.z_m[k] << ",0.9\n";
    }
    return write(name, s.str());
  }
  std::filesystem::path dir_;
};

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Truth E = 200 GPa, alpha = 0.05 /s (paper_plate(2, 1)), 0.1 mm noise on x, y, z at 250 fps.
MeasuredPath truth_track(double duration) {
  return testing::synthetic_plate_track(testing::paper_plate(2, 1), 250, duration, 1e-4, 5);
}

// E within 0.5 % (the required tolerance; the stds are ~0.01 %: truth and fit share the model).
TEST_F(PlateFitCli, FitsEFromAThreeDimensionalTrack) {
  if (testing::sanitized()) GTEST_SKIP() << "the 3D recovery in fit_plate_test covers the sanitized build";
  const MeasuredPath m = truth_track(3.0);
  const std::string exp = write("plate.yaml", kPlate);
  const std::string trk = track_csv(m, "track.csv");
  const Result r = run("fit " + exp + " " + trk + " -o " + path("fit.json") + " --trace " + path("trace.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(path("fit.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"youngs_modulus_pa", "youngs_modulus_std_pa", "alpha_per_s", "alpha_std_per_s", "time_shift_s",
                        "rms_residual_m", "iterations", "converged"})
    EXPECT_TRUE(j.contains(k)) << k;
  std::printf("  flexid fit: E %.6e +- %.3e Pa, alpha %.5f +- %.5f 1/s, %d iterations, %.2f s\n",
              j["youngs_modulus_pa"].get<double>(), j["youngs_modulus_std_pa"].get<double>(),
              j["alpha_per_s"].get<double>(), j["alpha_std_per_s"].get<double>(), j["iterations"].get<int>(),
              j["seconds"]["total"].get<double>());
  EXPECT_EQ(j["model"], "plate");
  EXPECT_EQ(j["dimensions"], 3);
  EXPECT_NEAR(j["youngs_modulus_pa"].get<double>(), 2e11, 0.005 * 2e11) << j.dump(1);
  EXPECT_NEAR(j["alpha_per_s"].get<double>(), 0.05, 0.005) << j.dump(1);
  const size_t lost = (m.size() + 4) / 10;
  EXPECT_EQ(j["samples"].get<size_t>(), m.size() - lost);
  EXPECT_EQ(j["residuals"].get<size_t>(), 3 * (m.size() - lost));
  std::ifstream tr(path("trace.csv"));
  std::string header;
  std::getline(tr, header);
  EXPECT_EQ(header, "t_s,x_m,y_m,x_fit_m,y_fit_m,z_m,z_fit_m");
}

TEST_F(PlateFitCli, NaNTextInZIsExitTwoWithOneLineAndNoOutput) {
  const std::string exp = write("plate.yaml", kPlate);
  const std::string trk = track_csv(truth_track(0.1), "bad.csv", 7);
  const Result r = run("fit " + exp + " " + trk + " -o " + path("fit.json"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("z_m"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("fit.json")));
  // An all-empty z_m column is a 2D track (exit 0, "dimensions": 2, two residuals per frame).
  {
    std::ifstream in(trk);
    std::ostringstream out;
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line)) {
      // frame,t_s,u,v,x,y,z,quality: drop the z cell's content.
      size_t c = 0;
      for (int commas = 0; commas < 6; ++commas) c = line.find(',', c) + 1;
      out << line.substr(0, c) << line.substr(line.find(',', c)) << "\n";
    }
    const std::string flat = write("flat.csv", out.str());
    // Without z this short track leaves alpha undetermined: written, exit 3, not a bad-input error.
    const Result r3 = run("fit " + exp + " " + flat + " -o " + path("fit2d.json"));
    ASSERT_TRUE(r3.code == 0 || r3.code == 3) << r3.err;
    std::ifstream jf(path("fit2d.json"));
    const nlohmann::json j = nlohmann::json::parse(jf);
    EXPECT_EQ(j["dimensions"], 2);
    EXPECT_EQ(j["residuals"].get<size_t>(), 2 * j["samples"].get<size_t>());
  }
  // A plate key error names the key.
  std::string text = kPlate;
  text.replace(text.find("mesh:"), 5, "meshh:");
  const Result r2 = run("fit " + write("bad.yaml", text) + " " + trk + " -o " + path("fit.json"));
  EXPECT_EQ(r2.code, 2);
  EXPECT_EQ(lines(r2.err), 1) << r2.err;
  EXPECT_NE(r2.err.find("meshh"), std::string::npos) << r2.err;
  EXPECT_FALSE(std::filesystem::exists(path("fit.json")));
}

// identify with a plate experiment: E from f1 of y_m by the gravity-aware plate estimate. The track
// is the same 2 x 1 model at 200 GPa, so the only differences from 200 GPa are f1's estimation error
// and the amplitude (+-9 mm about a 0.25 m sag) against the linearisation: f1 enters as
// E ~ f1^(1 / 0.16) (gravity makes f1 insensitive to E), so 0.05 % in f1 is 0.3 % in E; tolerance
// 0.5 % (measured +0.02 %). z_m (the plate's sideways motion from the 0.05 N lateral part of the
// release, a few hundredths of a mm: a 3D source with 1 um noise) must work as a signal too.
TEST_F(PlateFitCli, IdentifyTakesAPlateExperimentAndAnyColumn) {
  const MeasuredPath m =
      testing::synthetic_plate_track(testing::paper_plate(2, 1), 250, testing::sanitized() ? 3.0 : 8.0, 1e-6, 5);
  const std::string exp = write("plate.yaml", kPlate);
  const std::string trk = track_csv(m, "track.csv");
  Result r = run("identify " + trk + " --signal y_m --experiment " + exp + " -o " + path("id.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  {
    std::ifstream in(path("id.json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_TRUE(j.contains("youngs_modulus_pa")) << j.dump(1);
    EXPECT_EQ(j["youngs_modulus_method"], "ancf_plate_gravity_equilibrium");
    EXPECT_NEAR(j["youngs_modulus_pa"].get<double>(), 2e11, 0.005 * 2e11) << j["modes"][0].dump(1);
    EXPECT_EQ(j["youngs_modulus_estimates"].size(), 2u);
    std::printf("  identify y_m: f1 %.5f Hz, E %.6e Pa\n", j["modes"][0]["f_hz"].get<double>(),
                j["youngs_modulus_pa"].get<double>());
  }
  // z_m's lowest peak is not the bending mode f1 (gravity keeps the sideways motion stiff): E from
  // it is far outside the range of solids, so the result is written but marked untrusted (exit 3).
  r = run("identify " + trk + " --signal z_m --experiment " + exp + " -o " + path("idz.json"));
  ASSERT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(lines(r.err.substr(r.err.find("untrusted"))), 1) << r.err;
  std::ifstream in(path("idz.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["signal"], "z_m");
  ASSERT_FALSE(j["modes"].empty());
  EXPECT_FALSE(j["trusted"].get<bool>());
  bool implausible = false;
  for (const auto& w : j["warnings"])
    implausible |= w["code"] == "implausible_modulus" && w["concerns"] == "youngs_modulus_pa";
  EXPECT_TRUE(implausible) << j["warnings"].dump(1);
  std::printf("  identify z_m: lowest peak %.5f Hz, E %.3g Pa (untrusted)\n", j["modes"][0]["f_hz"].get<double>(),
              j["youngs_modulus_pa"].get<double>());
}

}  // namespace
}  // namespace flexid::identify
