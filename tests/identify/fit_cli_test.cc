// flexid fit through the binary: FIT.json's keys (interface.md), the trace, quality-0 frames left
// out, exit codes (bad input 2 with one line; a result that cannot be trusted 3 with one line), --window.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../cli_fixture.h"
#include "fit_test_util.h"

namespace flexid::identify {
namespace {

using Result = flexid::testing::Outcome;

class FitCli : public flexid::testing::CliTest {
 protected:
  FitCli() : CliTest("flexid_fit_cli") {}
  std::string path(const std::string& name) const { return p(name); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  // TRACK.csv of interface.md from a synthetic path; every 10th frame lost (quality 0, empty cells).
  std::string track_csv(const MeasuredPath& m) {
    std::ostringstream s;
    s << "frame,t_s,u_px,v_px,x_m,y_m,quality\n";
    s.precision(12);
    for (size_t k = 0; k < m.size(); ++k) {
      if (k % 10 == 5)
        s << k << "," << m.t_s[k] << ",,,,,0\n";
      else
        s << k << "," << m.t_s[k] << ",0,0," << m.x_m[k] << "," << m.y_m[k] << ",0.9\n";
    }
    return write("track.csv", s.str());
  }
  std::filesystem::path dir_;
};

const char* kExperiment = R"(beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.2e11
  elements: 2
tip_body:
  mass_kg: 0.020
gravity_m_s2: 9.81
damping: {alpha_per_s: 0.0}
simulation: {duration_s: 1.0, step_s: 1.0e-3}
)";

MeasuredPath truth_track(double duration) {
  ancf::BeamExperiment ex = testing::paper_case(2, duration);
  return testing::synthetic_track(ex, 250, duration, 0.0, 1e-4, 9);
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST_F(FitCli, WritesFitJsonAndTrace) {
  const double duration = testing::sanitized() ? 0.3 : 1.5;
  const MeasuredPath m = truth_track(duration);
  const std::string exp = write("exp.yaml", kExperiment);
  const std::string trk = track_csv(m);
  const Result r = run("fit " + exp + " " + trk + " -o " + path("fit.json") + " --trace " + path("trace.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(path("fit.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"youngs_modulus_pa", "youngs_modulus_std_pa", "alpha_per_s", "alpha_std_per_s", "time_shift_s",
                        "rms_residual_m", "iterations", "converged"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["converged"].get<bool>()) << j.dump(1);
  // The same model made the track: E to the noise level (4 of its std), quality-0 frames out.
  EXPECT_NEAR(j["youngs_modulus_pa"].get<double>(), 2e11, 4 * j["youngs_modulus_std_pa"].get<double>());
  const size_t lost = (m.size() + 4) / 10;
  EXPECT_EQ(j["samples"].get<size_t>(), m.size() - lost);
  std::ifstream tr(path("trace.csv"));
  std::string header, line;
  std::getline(tr, header);
  EXPECT_EQ(header, "t_s,x_m,y_m,x_fit_m,y_fit_m");
  size_t rows = 0;
  while (std::getline(tr, line)) ++rows;
  EXPECT_EQ(rows, m.size() - lost);
}

// fit.step_tolerance_of_std on rendered, compressed footage (videos/small_release, tracked here): the
// estimates start next to the optimum, where the simulated cost is smooth only to the simulation's
// Newton tolerance and Ceres's own tolerances (step_tolerance_of_std: 0) take over a dozen steps of about
// 1e-7 relative. The default stops within a few iterations, at E and alpha within 5 % of a std of
// Ceres's own optimum.
TEST_F(FitCli, StepToleranceOnTrackedFootageStopsNearCeresOwnOptimum) {
  if (testing::sanitized()) GTEST_SKIP() << "Release only (two 5 s fits)";
  const std::string sample = std::string(FLEXID_SOURCE_DIR) + "/videos/small_release/";
  const std::string trk = path("tracked.csv");
  ASSERT_EQ(run("track " + sample + "small_release.avi --calibration " + sample + "calibration.yaml -o " + trk).code, 0);
  const std::string yaml = flexid::testing::slurp(sample + "experiment.yaml");
  auto fitted = [&](const std::string& name, const std::string& fit_section) {
    const std::string exp = write(name + ".yaml", yaml + fit_section);
    const Result r = run("fit " + exp + " " + trk + " -o " + path(name + ".json"));
    EXPECT_EQ(r.code, 0) << r.err;
    std::ifstream in(path(name + ".json"));
    return nlohmann::json::parse(in);
  };
  const nlohmann::json stopped = fitted("stopped", "fit: {uncertainty_budget: false}\n");
  const nlohmann::json own = fitted("own", "fit: {uncertainty_budget: false, step_tolerance_of_std: 0}\n");
  std::printf("%d iterations (%s) against %d (%s)\n", stopped["iterations"].get<int>(),
              stopped["termination"].get<std::string>().c_str(), own["iterations"].get<int>(),
              own["termination"].get<std::string>().c_str());
  ASSERT_TRUE(stopped["converged"].get<bool>() && own["converged"].get<bool>());
  EXPECT_NE(stopped["termination"].get<std::string>().find("Step tolerance reached"), std::string::npos);
  EXPECT_LT(stopped["iterations"].get<int>(), own["iterations"].get<int>());
  for (const char* u : {"youngs_modulus_pa", "alpha_per_s"}) {
    const std::string sd = std::string(u) == "alpha_per_s" ? "alpha_std_per_s" : "youngs_modulus_std_pa";
    EXPECT_LT(std::abs(stopped[u].get<double>() - own[u].get<double>()), 0.05 * own[sd].get<double>()) << u;
  }
}

// fit.refit_tolerance: by default the structure inputs that carry a tenth of a total are refitted
// (their description says so and how many simulations it took); 0 leaves every one linearised, and
// a share of 1 or more is bad input.
TEST_F(FitCli, RefitToleranceChoosesRefitsOrTheLinearisedInputs) {
  const std::string trk = track_csv(truth_track(testing::sanitized() ? 0.3 : 1.5));
  auto descriptions = [&](const std::string& name, const std::string& fit_section) {
    const Result r = run("fit " + write(name + ".yaml", kExperiment + fit_section) + " " + trk + " -o " +
                         path(name + ".json"));
    EXPECT_EQ(r.code, 0) << r.err;
    std::ifstream in(path(name + ".json"));
    std::vector<std::string> out;
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const auto& c : j["uncertainty"]["youngs_modulus_pa"]["components"])
      if (c["description"].get<std::string>().rfind("the experiment's ", 0) == 0)
        out.push_back(c["description"].get<std::string>());
    return out;
  };
  const std::vector<std::string> refitted = descriptions("default", "");
  ASSERT_FALSE(refitted.empty());
  EXPECT_TRUE(std::any_of(refitted.begin(), refitted.end(), [](const std::string& d) {
    return d.find("refitted at +-1 standard uncertainty (") != std::string::npos;
  }));
  const std::vector<std::string> linearised = descriptions("linearised", "fit: {refit_tolerance: 0}\n");
  EXPECT_EQ(linearised.size(), refitted.size());
  for (const std::string& d : linearised) EXPECT_NE(d.find(", linearised"), std::string::npos) << d;
  const Result bad = run("fit " + write("bad.yaml", std::string(kExperiment) + "fit: {refit_tolerance: 1.5}\n") + " " +
                         trk + " -o " + path("bad.json"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("refit_tolerance"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(path("bad.json")));
}

// A fit stopped after one iteration: FIT.json is written with the reason, and the exit code is 3
// with one line on stderr saying why.
TEST_F(FitCli, NonConvergenceIsExitThreeWithOneLineAndTheJson) {
  const MeasuredPath m = truth_track(0.3);
  const std::string exp = write("exp.yaml", kExperiment);
  const std::string trk = track_csv(m);
  const Result r = run("fit " + exp + " " + trk + " --no-estimates --max-iterations 1 -o " + path("fit.json"));
  ASSERT_EQ(r.code, 3) << r.err;
  std::ifstream in(path("fit.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_FALSE(j["trusted"].get<bool>());
  EXPECT_NE(j["untrusted_reason"].get<std::string>().find("did not converge"), std::string::npos);
  ASSERT_FALSE(j["warnings"].empty());
  EXPECT_EQ(j["warnings"][0]["code"], "not_converged");
  EXPECT_EQ(j["warnings"][0]["severity"], "untrusted");
  const std::string after = r.err.substr(r.err.find("flexid fit: E"));
  EXPECT_EQ(lines(after), 2) << r.err;  // the summary, then the one line of exit code 3
  EXPECT_NE(after.find("flexid fit: untrusted result: the fit did not converge"), std::string::npos) << r.err;
}

TEST_F(FitCli, BadInputIsExitTwoWithOneLineAndNoOutput) {
  const std::string exp = write("exp.yaml", kExperiment);
  Result r = run("fit " + exp + " " + path("missing.csv") + " -o " + path("fit.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("missing.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("fit.json")));
  const std::string bad = write("bad.yaml", std::string(kExperiment) + "fit: {time_shft: true}\n");
  const std::string trk = track_csv(truth_track(0.1));
  r = run("fit " + bad + " " + trk + " -o " + path("fit.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("time_shft"), std::string::npos) << r.err;
  // A simulation that cannot run (the tip struck at 300 m/s): exit 2, one line, no FIT.json.
  const std::string struck =
      std::string(kExperiment) + "initial: {shape: tip_velocity, tip_velocity_m_s: [0.0, -300.0]}\n";
  r = run("fit " + write("struck.yaml", struck) + " " + trk + " -o " + path("fit.json"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("fit.json")));
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

// A record that begins 0.4 s before the release (the tip held still): fitted whole, the model cannot
// follow it (exit 3); with --window 0.4,4.0 the experiment's release is at the window's start and the
// fit recovers the truth (same model: E within 0.5 %), the trace keeps the track's own times, and
// identify analyses the window's frames only. A window that is not T0 < T1 is bad input.
TEST_F(FitCli, WindowCutsTheRecordToTheFreeDecay) {
  const double end = testing::sanitized() ? 3.0 : 4.0;  // at least 2.5 cycles of the 1.06 Hz swing
  const std::string window = " --window 0.4," + std::to_string(end);
  ancf::BeamExperiment ex = testing::paper_case(2, end);
  const MeasuredPath m = testing::synthetic_track(ex, 250, end, -0.4, 1e-4, 4);
  const std::string exp = write("exp.yaml", kExperiment);
  const std::string trk = track_csv(m);
  // The sanitized build leaves out the budget's simulations (quick): these tests are about windows.
  const std::string quick = testing::sanitized() ? " --uncertainty quick" : "";
  Result r = run("fit " + exp + " " + trk + quick + " -o " + path("whole.json"));
  EXPECT_EQ(r.code, 3) << r.err;
  r = run("fit " + exp + " " + trk + window + quick + " -o " + path("fit.json") + " --trace " + path("trace.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(path("fit.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["youngs_modulus_pa"].get<double>(), 2e11, 0.005 * 2e11);
  EXPECT_DOUBLE_EQ(j["window"]["t0_s"].get<double>(), 0.4);
  std::ifstream tr(path("trace.csv"));
  std::string header, first;
  std::getline(tr, header);
  std::getline(tr, first);
  EXPECT_NEAR(std::stod(first.substr(0, first.find(','))), 0.4, 1e-9) << first;
  r = run("identify " + trk + window + " -o " + path("id.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream id(path("id.json"));
  const nlohmann::json k = nlohmann::json::parse(id);
  const size_t frames = static_cast<size_t>(std::lround(end * 250)) - 100 + 1;  // 100 .. end * 250
  const size_t in_window = frames - frames / 10;  // every 10th lost
  EXPECT_EQ(k["samples"].get<size_t>(), in_window);
  EXPECT_DOUBLE_EQ(k["window"]["t1_s"].get<double>(), end);
  r = run("fit " + exp + " " + trk + " --window 2,1 -o " + path("bad.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--window"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("bad.json")));
}

}  // namespace
}  // namespace flexid::identify

namespace flexid::identify {
namespace {

// Held still for 1 s (more than half the 0.94 s period), then released: fit and identify find the
// release themselves (free_decays.h). The fit takes the release as t = 0 (same model: E within
// 0.5 %) and says so in FIT.json; identify lists the decay under `segments`, starting within two
// frames of 1 s.
TEST_F(FitCli, TheReleaseIsFoundWithoutAWindow) {
  const double end = 4.0;  // 3 s of motion: a shorter one leaves E to less than 0.5 % (the release is
                          // found a frame late: the straight beam starts to fall slowly)
  ancf::BeamExperiment ex = testing::paper_case(2, end);
  const MeasuredPath m = testing::synthetic_track(ex, 250, end, -1.0, 1e-4, 6);
  const std::string exp = write("exp.yaml", kExperiment);
  const std::string trk = track_csv(m);
  const std::string quick = testing::sanitized() ? " --uncertainty quick" : "";  // as above
  Result r = run("fit " + exp + " " + trk + quick + " -o " + path("fit.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(path("fit.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["youngs_modulus_pa"].get<double>(), 2e11, 0.005 * 2e11);
  EXPECT_NEAR(j["time_origin_s"].get<double>(), 1.0, 2.0 / 250);
  EXPECT_NE(j["window_source"].get<std::string>().find("release"), std::string::npos);
  r = run("identify " + trk + " -o " + path("id.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream id(path("id.json"));
  const nlohmann::json k = nlohmann::json::parse(id);
  ASSERT_EQ(k["segments"].size(), 1u) << k["segments"].dump(1);
  EXPECT_EQ(k["segments"][0]["start"], "release");
  EXPECT_NEAR(k["segments"][0]["start_s"].get<double>(), 1.0, 2.0 / 250);
  bool said = false;
  for (const auto& w : k["warnings"]) said |= w["code"] == "free_decays";
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace flexid::identify
