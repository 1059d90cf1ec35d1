// Limits before allocation: every count and size a user gives is checked against the memory a
// command may use (resource_limits.h) or a stated cap, through the command line: exit 2, one line
// naming the file or option, nothing written.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "../cli_fixture.h"

namespace flexid::app {
namespace {

using flexid::testing::CliTest;
using flexid::testing::Outcome;
namespace fs = std::filesystem;

class Limits : public CliTest {
 protected:
  Limits() : CliTest("flexid_limits") {}
  std::string sample(const std::string& file) const { return std::string(FLEXID_SOURCE_DIR) + "/videos/small_release/" + file; }
  // The bundled experiment with its simulation line replaced.
  std::string experiment(const std::string& simulation) const {
    std::ifstream in(sample("experiment.yaml"));
    std::ofstream out(p("exp.yaml"));
    std::string line;
    while (std::getline(in, line)) out << (line.rfind("simulation:", 0) == 0 ? simulation : line) << "\n";
    return p("exp.yaml");
  }
  void expect_refused(const Outcome& o, const std::string& expected, const std::string& output) const {
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(expected), std::string::npos) << o.err;
    EXPECT_EQ(flexid::testing::lines(o.err), 1) << o.err;
    EXPECT_EQ(o.err.find("bad_alloc"), std::string::npos) << o.err;
    if (!output.empty()) {
      EXPECT_FALSE(fs::exists(output)) << output;
    }
  }
};

// 1e9 s in steps of 1 ms is 1e12 steps: terabytes, on any machine. The line is experiment.yaml's
// simulation line (the 14th of the bundled file).
TEST_F(Limits, SimulationDurationBeyondMemory) {
  const std::string exp = experiment("simulation: {duration_s: 1e9, step_s: 1.0e-3}");
  expect_refused(run("simulate " + exp + " -o " + p("sim.csv")), "exp.yaml:14: 'simulation.duration_s' / 'simulation.step_s' = 1e+12 steps",
                 p("sim.csv"));
  expect_refused(run("fit " + exp + " " + p("none.csv")), "exp.yaml:14: 'simulation.duration_s'", "");
}

// FLEXID_MEMORY_LIMIT_MB sets the budget: 10 s in 1 ms steps is 1e4 steps x 512 B = 4.9 MiB (by
// hand), refused under 4 MiB; 0.05 s (50 steps, 25 kB) is simulated under the same budget.
TEST_F(Limits, BudgetFromTheEnvironment) {
  const std::string exp = experiment("simulation: {duration_s: 10.0, step_s: 1.0e-3}");
  const std::string env = "FLEXID_MEMORY_LIMIT_MB=4 ";
  const std::string cmd = env + std::string(FLEXID_BINARY) + " simulate " + exp + " -o " + p("sim.csv") + " 2>" + p("err.txt");
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  const std::string err = flexid::testing::slurp(p("err.txt"));
  EXPECT_NE(err.find("needs about 5 MiB of memory, more than the 4 MiB (FLEXID_MEMORY_LIMIT_MB)"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(p("sim.csv")));
  const std::string small = experiment("simulation: {duration_s: 0.05, step_s: 1.0e-3}");
  const std::string ok = env + std::string(FLEXID_BINARY) + " simulate " + small + " -o " + p("sim.csv") + " 2>" + p("err.txt");
  EXPECT_EQ(WEXITSTATUS(std::system(ok.c_str())), 0) << flexid::testing::slurp(p("err.txt"));
  EXPECT_EQ(flexid::testing::read_csv(p("sim.csv")).size(), 52u);  // the header and t = 0, 1, ..., 50 ms
}

// A track whose last t_s is 1e9 s: the fit would simulate 1e12 steps.
TEST_F(Limits, FitOfATrackSpanningTooLong) {
  std::ofstream(p("track.csv")) << "frame,t_s,u_px,v_px,x_m,y_m,quality\n0,0,10,10,0.4,0.0,1\n1,0.001,10,10,0.4,0.0,1\n"
                                   "2,1e9,10,10,0.4,0.0,1\n";
  expect_refused(run("fit " + sample("experiment.yaml") + " " + p("track.csv") + " --window 0,2e9 -o " + p("fit.json")),
                 "track.csv: fitting up to t_s = 1e+09 s with simulation.step_s = 0.001 s", p("fit.json"));
}

TEST_F(Limits, SynthResolutionFramesAndDuration) {
  const std::string base = "synth " + sample("experiment.yaml") + " --calibration " + sample("calibration.yaml") + " -o " + p("v.avi");
  // 8192 x 8192 px x 16^2 samples x 24 B = 386 GiB.
  expect_refused(run(base + " --width 8192 --height 8192 --supersample 16"), "--width: 8192x8192 px frames at --supersample 16", p("v.avi"));
  // 5 s x 1e8 fps = 5e8 frames, over the stated 1e7.
  expect_refused(run(base + " --fps 1e8"), "--fps: 5e+08 frames (the duration 5 s x --fps 1e+08) are more than the 10000000", p("v.avi"));
  expect_refused(run(base + " --duration-s 1e9"), "--duration-s: the simulation of 1e+09 s", p("v.avi"));
}

TEST_F(Limits, FrameRatesAndJobs) {
  expect_refused(run("report " + p("") + " --fps 0"), "flexid report: --fps: must be a positive number (> 0), not '0'", "");
  expect_refused(run("track " + p("x.avi") + " --fps 0"), "flexid track: --fps: must be a positive number (> 0), not '0'", "");
  expect_refused(run("run x.avi --experiment e.yaml --calibration c.yaml --out " + p("o") + " --fps -5"), "--fps: must be a positive number", "");
  expect_refused(run("batch " + p("") + " --out " + p("o") + " -j 5000"), "--jobs: must be a whole number in [1, 1024], not '5000'", "");
}

std::string cih(const std::string& width, const std::string& height, const std::string& frames) {
  return "#Camera Information Header\r\nRecord Rate(fps) : 1000\r\nTotal Frame : " + frames +
         "\r\nSave Step : 1\r\nImage Width : " + width + "\r\nImage Height : " + height +
         "\r\nColor Type : Mono\r\nColor Bit : 16\r\nFile Format : MRaw\r\nEND\r\n";
}

// A .cih claiming 65536 x 65536 px frames (8 GiB each) is refused before a frame buffer is made; one
// claiming 1e12 frames over a file of two (blank) is read, not allocated for: the tracker gets to the
// first frame and finds no target there.
TEST_F(Limits, PhotronHeaderSizes) {
  std::ofstream(p("rec.cih"), std::ios::binary) << cih("65536", "65536", "2");
  std::ofstream(p("rec.mraw"), std::ios::binary) << std::string(64, '\0');
  expect_refused(run("track " + p("rec.cih") + " -o " + p("t.csv")), "rec.cih: the .cih image size 65536 x 65536 px is more than 64 Mpx",
                 p("t.csv"));
  std::ofstream(p("rec.cih"), std::ios::binary) << cih("16", "16", "1000000000000");
  std::ofstream(p("rec.mraw"), std::ios::binary) << std::string(2 * 16 * 16 * 2, '\0');
  expect_refused(run("track " + p("rec.cih") + " -o " + p("t.csv")), "rec.cih: found 0 of 1 circular targets in the first frame", p("t.csv"));
}

}  // namespace
}  // namespace flexid::app
