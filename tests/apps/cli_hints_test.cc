// The hints of the command line's errors, exactly as printed: an unknown option or verb with the
// nearest name, a value out of range naming the option and the range, a missing TRACK.csv column
// with the columns there are, a track without a calibration. Each is one line on stderr, exit
// code 2, and no output file.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../cli_fixture.h"

namespace flexid::testing {
namespace {

class CliHints : public CliTest {
 protected:
  CliHints() : CliTest("flexid_hints") {}
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(p(name)) << text;
    return p(name);
  }
  // `flexid ARGS -o OUT` prints exactly `line` (one line), exits 2 and writes no OUT.
  void expect_refused(const std::string& args, const std::string& line, const std::string& out_flag = "-o") const {
    const std::string out = p("out.file");
    const Outcome r = run(args + " " + out_flag + " " + out);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err, line + "\n") << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
};

// A track of a 5 Hz oscillation in pixels; x_m, y_m empty in every frame (tracked without a calibration).
std::string uncalibrated_track() {
  std::string csv = "frame,t_s,u_px,v_px,x_m,y_m,quality\n";
  for (int k = 0; k < 200; ++k) {
    const double t = k / 100.0;
    csv += std::to_string(k) + "," + std::to_string(t) + ",320," + std::to_string(240 + 20 * std::sin(31.4 * t)) + ",,,1\n";
  }
  return csv;
}

const char* kBeam = R"(beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  elements: 4
simulation: {duration_s: 0.05, step_s: 1.0e-3}
)";

TEST_F(CliHints, UnknownOptionSuggestsTheNearest) {
  expect_refused("track video.avi --fsp 500", "flexid track: unknown option '--fsp' (did you mean '--fps'?)");
  expect_refused("track video.avi --fsp=500", "flexid track: unknown option '--fsp' (did you mean '--fps'?)");
  // Before a required option it would have been: "--square-m is required".
  expect_refused("calibrate images/ --squre-m 0.02",
                 "flexid calibrate: unknown option '--squre-m' (did you mean '--square-m'?)");
  expect_refused("fit exp.yaml track.csv --max-iteration 5",
                 "flexid fit: unknown option '--max-iteration' (did you mean '--max-iterations'?)");
}

TEST_F(CliHints, UnknownOptionFarFromAnyListsTheOptions) {
  expect_refused("identify track.csv --fps 5",
                 "flexid identify: unknown option '--fps' (options: -h/--help, --signal, --experiment, -o/--output, --window)");
}

TEST_F(CliHints, UnknownVerbSuggestsTheNearest) {
  const std::string verbs = "verbs: simulate track calibrate identify fit synth report run demo batch)";
  expect_refused("simulat exp.yaml", "flexid: unknown verb 'simulat' (did you mean 'simulate'? " + verbs);
  expect_refused("indentify t.csv", "flexid: unknown verb 'indentify' (did you mean 'identify'? " + verbs);
  expect_refused("xyzzy", "flexid: unknown verb 'xyzzy' (" + verbs);
}

TEST_F(CliHints, ImpossibleValuesNameTheOptionAndTheRange) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"track v.avi --fps 0", "flexid track: --fps: must be a positive number (> 0), not '0'"},
      {"track v.avi --fps -100", "flexid track: --fps: must be a positive number (> 0), not '-100'"},
      {"track v.avi --fps nan", "flexid track: --fps: must be a positive number (> 0), not 'nan'"},
      {"track v.avi --fps inf", "flexid track: --fps: must be a positive number (> 0), not 'inf'"},
      {"track v.avi --targets 0", "flexid track: --targets: must be a whole number >= 1, not '0'"},
      {"track v.avi --patch 3", "flexid track: --patch: must be a whole number >= 5, not '3'"},
      {"track v.avi --min-quality 1", "flexid track: --min-quality: must be a number in [0, 1), not '1'"},
      {"calibrate imgs/ --square-m 0", "flexid calibrate: --square-m: must be a positive number (> 0), not '0'"},
      {"calibrate imgs/ --square-m 0.02 --max-views 0",
       "flexid calibrate: --max-views: must be a whole number >= 1, not '0'"},
      {"calibrate imgs/ --square-m 0.02 --plane-view -1",
       "flexid calibrate: --plane-view: must be a whole number >= 0, not '-1'"},
      {"fit e.yaml t.csv --max-iterations 0", "flexid fit: --max-iterations: must be a whole number >= 1, not '0'"},
      {"fit e.yaml t.csv --loss-scale 0", "flexid fit: --loss-scale: must be a positive number (> 0), not '0'"},
      {"fit e.yaml t.csv --max-time-shift -0.1", "flexid fit: --max-time-shift: must be a number >= 0, not '-0.1'"},
      {"fit e.yaml t.csv --time-shift inf", "flexid fit: --time-shift: must be a finite number, not 'inf'"},
      {"synth e.yaml --calibration c.yaml --fps 0", "flexid synth: --fps: must be a positive number (> 0), not '0'"},
      {"synth e.yaml --calibration c.yaml --width 4", "flexid synth: --width: must be a whole number in [8, 8192], not '4'"},
      {"synth e.yaml --calibration c.yaml --subframes 0",
       "flexid synth: --subframes: must be a whole number in [1, 64], not '0'"},
      {"synth e.yaml --calibration c.yaml --exposure-s -1", "flexid synth: --exposure-s: must be a number >= 0, not '-1'"},
      {"synth e.yaml --calibration c.yaml --duration-s 0",
       "flexid synth: --duration-s: must be a positive number (> 0), not '0'"},
      {"synth e.yaml --calibration c.yaml --flicker 1", "flexid synth: --flicker: must be a number in [0, 1), not '1'"},
      {"synth e.yaml --calibration c.yaml --k1 1", "flexid synth: --k1: must be a number in (-1, 1), not '1'"},
      {"synth e.yaml --calibration c.yaml --bit-depth 12", "flexid synth: --bit-depth: must be 8 or 16, not '12'"},
      {"synth e.yaml --calibration c.yaml --target-ring 1",
       "flexid synth: --target-ring: must be a number in (0, 1), not '1'"},
      {"synth e.yaml --calibration c.yaml --tip-depth-m 0",
       "flexid synth: --tip-depth-m: must be a positive number (> 0), not '0'"},
  };
  for (const auto& [args, line] : cases) expect_refused(args, line);
  expect_refused("run v.avi --experiment e.yaml --calibration c.yaml --fps 0",
                 "flexid run: --fps: must be a positive number (> 0), not '0'", "--out");
}

TEST_F(CliHints, MissingColumnListsTheColumnsAndTheNearest) {
  const std::string track = write("track.csv", uncalibrated_track());
  expect_refused("identify " + track + " --signal u_pix",
                 "flexid identify: error: " + track +
                     ":1: no column 'u_pix' (did you mean 'u_px'?); the header has frame, t_s, u_px, v_px, x_m, y_m, "
                     "quality");
  expect_refused("identify " + track + " --signal height",
                 "flexid identify: error: " + track +
                     ":1: no column 'height'; the header has frame, t_s, u_px, v_px, x_m, y_m, quality");
}

TEST_F(CliHints, UncalibratedTrackSuggestsThePixels) {
  const std::string track = write("track.csv", uncalibrated_track());
  expect_refused("identify " + track,
                 "flexid identify: error: " + track +
                     ": 'y_m' is empty in every frame: the track has no calibration; analyse the pixels with "
                     "--signal v_px (v is the vertical image axis, the analogue of y), or track again with "
                     "`flexid track --calibration CAL.yaml`");
  expect_refused("identify " + track + " --signal x_m",
                 "flexid identify: error: " + track +
                     ": 'x_m' is empty in every frame: the track has no calibration; analyse the pixels with "
                     "--signal u_px (u is the horizontal image axis), or track again with "
                     "`flexid track --calibration CAL.yaml`");
  // The pixel signal the hint names is analysed: about 5 Hz (31.4 rad/s).
  const Outcome ok = run("identify " + track + " --signal v_px -o " + p("id.json"));
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(p("id.json")));
}

TEST_F(CliHints, FitOfAnUncalibratedTrackSuggestsACamera) {
  const std::string track = write("track.csv", uncalibrated_track());
  const std::string exp = write("exp.yaml", kBeam);
  expect_refused("fit " + exp + " " + track,
                 "flexid fit: error: " + track +
                     ": no frame with quality > 0 and x_m, y_m: the track has no calibration (x_m, y_m are empty); fit "
                     "its pixels with --calibration CAL.yaml holding one perspective camera (cameras:), or track again "
                     "with `flexid track --calibration CAL.yaml`");
}

}  // namespace
}  // namespace flexid::testing
