// Two cameras on the command line: the inputs `flexid track LEFT RIGHT`, `flexid synth -o LEFT
// RIGHT`, `flexid run LEFT RIGHT` and `flexid calibrate --stereo` refuse, each with one line naming
// the file, exit 2 and no output file.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../cli_fixture.h"
#include "../tracker/stereo_scene.h"

namespace fs = std::filesystem;

namespace flexid::app {
namespace {

using flexid::testing::Outcome;
using flexid::testing::lines;
using flexid::testing::read_csv;

class StereoCli : public flexid::testing::CliTest {
 protected:
  StereoCli() : CliTest("flexid_stereo_cli") {}
  void SetUp() override {
    CliTest::SetUp();
    tracker::test::write_stereo_footage(p("left"), p("right"), p("stereo.yaml"), 4, {320, 240});
  }
  // The command failed with one line holding `needle`, and wrote nothing.
  void refused(const std::string& args, const std::string& needle, const std::string& output = "t.csv") {
    const Outcome o = run(args);
    EXPECT_EQ(o.code, 2) << args << "\n" << o.err;
    EXPECT_EQ(lines(o.err), 1) << o.err;
    EXPECT_NE(o.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << o.err;
    EXPECT_FALSE(fs::exists(p(output)));
  }
  std::string pair() const { return p("left") + " " + p("right"); }
};

TEST_F(StereoCli, TrackRefusesAMismatchedPair) {
  refused("track " + pair() + " -o " + p("t.csv"), "--calibration: two footage paths");
  // One camera (the first entry alone) for two videos.
  std::string text = flexid::testing::slurp(p("stereo.yaml"));
  std::ofstream(p("one.yaml")) << text.substr(0, text.find("  - name: right"));
  refused("track " + pair() + " --calibration " + p("one.yaml") + " -o " + p("t.csv"), "one.yaml: holds one camera");
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " --targets 2 -o " + p("t.csv"), "--targets: two cameras follow one target");
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " --seed 160,120 -o " + p("t.csv"), "--seed: with two cameras give two");
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " --roi 0,0,100,100 -o " + p("t.csv"), "--roi: applies to one camera's image");
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " --method template -o " + p("t.csv"),
          "--method template: needs --seed U1,V1 --seed U2,V2");
  // Camera 2's recording one frame short; with --partial the common frames are written.
  fs::remove(p("right/frame_000003.png"));
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " -o " + p("t.csv"), p("right") + ": " + p("left") + " has 4 frames and " +
                                                                                          p("right") + " 3");
  const Outcome o = run("track " + pair() + " --calibration " + p("stereo.yaml") + " --partial -o " + p("t.csv"));
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find("wrote the first 3 (--partial)"), std::string::npos) << o.err;
  EXPECT_EQ(read_csv(p("t.csv")).size(), 4u);
  fs::remove(p("t.csv"));
  // Another frame rate in camera 2's folder.
  std::ofstream(p("right/fps")) << "250\n";
  fs::copy_file(p("left/frame_000003.png"), p("right/frame_000003.png"));
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " -o " + p("t.csv"), p("right") + ": runs at 250");
}

TEST_F(StereoCli, TrackRefusesFootageOfAnotherSize) {
  std::string text = flexid::testing::slurp(p("stereo.yaml"));
  text.replace(text.find("image_size_px: [320, 240]"), 25, "image_size_px: [640, 480]");  // camera 1's
  std::ofstream(p("stereo.yaml")) << text;
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " -o " + p("t.csv"),
          p("left") + ": is 320 x 240 px, but camera 1 of " + p("stereo.yaml") + " was calibrated at 640 x 480 px");
}

// Two outputs need two cameras, and two cameras two outputs; nothing is written (not the truth either).
TEST_F(StereoCli, SynthRefusesAMismatchedCalibration) {
  const std::string plate = (fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate").string();
  const std::string ex = plate + "/truth.yaml --duration-s 0.05 --truth " + p("truth.csv");
  refused("synth " + ex + " --calibration " + plate + "/calibration.yaml -o " + p("l.avi") + " " + p("r.avi"),
          plate + "/calibration.yaml: holds one camera, and synth was given two outputs", "l.avi");
  EXPECT_FALSE(fs::exists(p("r.avi")));
  EXPECT_FALSE(fs::exists(p("truth.csv")));
  refused("synth " + ex + " --calibration " + p("stereo.yaml") + " -o " + p("l.avi"),
          p("stereo.yaml") + ": holds two cameras (a stereo pair), and synth was given one output", "l.avi");
  std::ofstream(p("planar.yaml")) << "origin_px: [20.0, 30.0]\nmetres_per_px: 2.5e-3\nx_axis_deg: 0.0\n";
  refused("synth " + ex + " --calibration " + p("planar.yaml") + " -o " + p("l.avi") + " " + p("r.avi"),
          p("planar.yaml") + ": holds a planar calibration", "l.avi");
  refused("synth " + ex + " --calibration " + p("stereo.yaml") + " -o " + p("l.avi") + " " + p("l.avi"),
          "the two views need two outputs", "l.avi");
  EXPECT_FALSE(fs::exists(p("truth.csv")));
}

// run: the footage against the calibration, and the target's options where they have no effect, are
// refused before the output folder is made.
TEST_F(StereoCli, RunRefusesAMismatchedPair) {
  const std::string ex = " --experiment " + (fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate_stereo" / "experiment.yaml").string();
  const std::string out = " --out " + p("out");
  std::string text = flexid::testing::slurp(p("stereo.yaml"));
  std::ofstream(p("one.yaml")) << text.substr(0, text.find("  - name: right"));
  refused("run " + pair() + ex + " --calibration " + p("one.yaml") + out,
          p("one.yaml") + ": holds one camera, and `flexid run` was given two videos", "out");
  refused("run " + p("left") + ex + " --calibration " + p("stereo.yaml") + out,
          p("stereo.yaml") + ": holds two cameras (a stereo pair), and `flexid run` was given one video", "out");
  refused("run " + p("left") + ex + " --calibration " + p("one.yaml") + " --target-diameter-m 0.02" + out,
          "--target-diameter-m: corrects the triangulation of two cameras; one video was given", "out");
  refused("run " + p("left") + ex + " --calibration " + p("one.yaml") + " --target-ring 0.2" + out,
          "--target-ring: describes the target of two cameras' oblique-disk correction; one video was given", "out");
  refused("run " + pair() + ex + " --calibration " + p("stereo.yaml") + " --target-ring 0.2" + out,
          "--target-ring: has no effect without --target-diameter-m", "out");
  // track alike.
  refused("track " + p("left") + " --calibration " + p("one.yaml") + " --target-ring 0.2 -o " + p("t.csv"),
          "--target-ring: describes the target of two cameras' oblique-disk correction; one footage path was given");
  refused("track " + pair() + " --calibration " + p("stereo.yaml") + " --target-ring 0.2 -o " + p("t.csv"),
          "--target-ring: has no effect without --target-diameter-m");
}

TEST_F(StereoCli, CalibrateRefusesFootageWithoutBoards) {
  // One frame of the four searched (a search that finds no board is slow).
  refused("calibrate --stereo " + pair() + " --square-m 0.025 --max-views 1 -o " + p("s.yaml"),
          "(camera 2): the board is seen by both cameras in 0 of 1 view pairs; at least 4 are needed; camera 1 misses the board in "
          "frame 0; camera 2 misses the board in frame 0",
          "s.yaml");
  fs::remove(p("right/frame_000003.png"));
  refused("calibrate --stereo " + pair() + " --square-m 0.025 -o " + p("s.yaml"), p("right") + ": holds 3 frames and " + p("left") + " 4", "s.yaml");
  refused("calibrate --stereo " + pair() + " --square-m 0.025 --plane-view 1 -o " + p("s.yaml"), "--plane-view: does not apply to --stereo",
          "s.yaml");
}

}  // namespace
}  // namespace flexid::app
