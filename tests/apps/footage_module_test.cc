// The footage module (libflexid_footage.so) is loaded on first use: a copy of the flexid binary
// without it beside it still simulates and prints its help, and a footage verb ends in one line naming
// the module's path and the loader's reason, exit code 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../cli_fixture.h"
#include "flexid/tracker/footage_io.h"

namespace {

namespace fs = std::filesystem;
using flexid::testing::Outcome;

const char* kExperiment = R"(beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  elements: 4
tip_body:
  mass_kg: 0.005
gravity_m_s2: 9.81
simulation: {duration_s: 0.01, step_s: 1.0e-3}
)";

class FootageModule : public flexid::testing::CliTest {
 protected:
  FootageModule() : CliTest("flexid_module") {}
  void SetUp() override {
    CliTest::SetUp();
    // The last place looked at is the libdir flexid was configured for: an installed module there
    // would be found by the copy too.
    if (fs::exists(flexid::tracker::footage_module_paths().back())) GTEST_SKIP() << "a footage module is installed";
    fs::create_directories(dir_ / "bin");
    fs::copy_file(FLEXID_BINARY, dir_ / "bin" / "flexid");
    fs::permissions(dir_ / "bin" / "flexid", fs::perms::owner_all);
    std::ofstream(p("exp.yaml")) << kExperiment;
    std::ofstream(p("clip.avi")) << "not a video";
    std::ofstream(p("cal.yaml")) << "origin_px: [20.0, 30.0]\nmetres_per_px: 2.5e-3\nx_axis_deg: 0.0\n";
  }
  /// The copy, `ARGS`.
  Outcome run_copy(const std::string& args) const {
    const std::string err = p("stderr.txt");
    const std::string cmd = (dir_ / "bin" / "flexid").string() + " " + args + " 2>" + err + " >/dev/null";
    const int status = std::system(cmd.c_str());
    return {WEXITSTATUS(status), flexid::testing::slurp(err)};
  }
};

TEST_F(FootageModule, VerbsWithoutFootageRunWithoutIt) {
  EXPECT_EQ(run_copy("--help").code, 0);
  const Outcome r = run_copy("simulate " + p("exp.yaml") + " -o " + p("sim.csv"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(flexid::testing::lines(flexid::testing::slurp(p("sim.csv"))), 12);  // header + t = 0 .. 10 ms
}

TEST_F(FootageModule, FootageVerbNamesTheMissingModule) {
  const Outcome r = run_copy("track " + p("clip.avi") + " -o " + p("t.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(flexid::testing::lines(r.err), 1) << r.err;
  const std::string module = (dir_ / "bin" / flexid::tracker::kFootageModuleName).string();
  EXPECT_NE(r.err.find("cannot load the footage module " + module + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No such file or directory"), std::string::npos) << "dlerror()'s reason: " << r.err;
  EXPECT_FALSE(fs::exists(p("t.csv")));
}

TEST_F(FootageModule, FootageVerbNamesABrokenModule) {
  const std::string module = (dir_ / "bin" / flexid::tracker::kFootageModuleName).string();
  std::ofstream(module) << std::string(4096, 'x');  // longer than an ELF header, not one
  const Outcome r = run_copy("synth " + p("exp.yaml") + " --calibration " + p("cal.yaml") + " -o " + p("clip.mkv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(flexid::testing::lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("cannot load the footage module " + module + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("invalid ELF header"), std::string::npos) << "dlerror()'s reason: " << r.err;
  EXPECT_FALSE(fs::exists(p("clip.mkv")));
}

}  // namespace
