// Impossible values in experiment.yaml (a zero or negative length, density, element count, step,
// duration, ...) are refused naming the file, the line, the key and the range, exactly as printed;
// exit code 2 and no output file.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../cli_fixture.h"

namespace flexid::testing {
namespace {

const char* kBeam = R"(beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  elements: 4
tip_body:
  mass_kg: 0.005
damping: {alpha_per_s: 0.1}
simulation: {duration_s: 0.05, step_s: 1.0e-3}
fit: {loss_scale_m: 1.0e-3, max_iterations: 20}
)";

const char* kPlate = R"(plate:
  length_m: 0.4
  width_m: 0.204
  thickness_m: 0.0004
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  poisson_ratio: 0.3
  mesh: [2, 1]
tip_body: {mass_kg: 0.4}
simulation: {duration_s: 0.02, step_s: 1.0e-3}
)";

class YamlRanges : public CliTest {
 protected:
  YamlRanges() : CliTest("flexid_yaml_ranges") {}
  // `text` with `from` replaced by `to`, simulated: exactly "flexid simulate: error: FILE:LINE: what".
  void expect_refused(const std::string& text, const std::string& from, const std::string& to, int line,
                      const std::string& what) const {
    std::string t = text;
    ASSERT_NE(t.find(from), std::string::npos) << from;
    t.replace(t.find(from), from.size(), to);
    const std::string exp = p("exp.yaml"), out = p("sim.csv");
    std::ofstream(exp) << t;
    const Outcome r = run("simulate " + exp + " -o " + out);
    EXPECT_EQ(r.code, 2) << to;
    EXPECT_EQ(r.err, "flexid simulate: error: " + exp + ":" + std::to_string(line) + ": " + what + "\n") << to;
    EXPECT_FALSE(std::filesystem::exists(out)) << to;
  }
};

TEST_F(YamlRanges, TheUnchangedFilesSimulate) {
  for (const char* text : {kBeam, kPlate}) {
    std::ofstream(p("exp.yaml")) << text;
    const Outcome r = run("simulate " + p("exp.yaml") + " -o " + p("sim.csv"));
    EXPECT_EQ(r.code, 0) << r.err;
  }
}

TEST_F(YamlRanges, Beam) {
  expect_refused(kBeam, "length_m: 0.400", "length_m: -0.4", 2,
                 "'beam.length_m' must be a positive number (> 0), not '-0.4'");
  expect_refused(kBeam, "diameter_m: 0.001", "diameter_m: 0", 3,
                 "'beam.cross_section.diameter_m' must be a positive number (> 0), not '0'");
  expect_refused(kBeam, "density_kg_m3: 7850", "density_kg_m3: 0", 4,
                 "'beam.density_kg_m3' must be a positive number (> 0), not '0'");
  expect_refused(kBeam, "youngs_modulus_pa: 2.0e11", "youngs_modulus_pa: -2e11", 5,
                 "'beam.youngs_modulus_pa' must be a positive number (> 0), not '-2e11'");
  expect_refused(kBeam, "elements: 4", "elements: 0", 6, "'beam.elements' must be a whole number in [1, 4096], not '0'");
  expect_refused(kBeam, "mass_kg: 0.005", "mass_kg: -0.005", 8, "'tip_body.mass_kg' must be a number >= 0, not '-0.005'");
  expect_refused(kBeam, "alpha_per_s: 0.1", "alpha_per_s: -0.1", 9,
                 "'damping.alpha_per_s' must be a number >= 0, not '-0.1'");
}

TEST_F(YamlRanges, SimulationAndFit) {
  expect_refused(kBeam, "duration_s: 0.05", "duration_s: 0", 10,
                 "'simulation.duration_s' must be a positive number (> 0), not '0'");
  expect_refused(kBeam, "step_s: 1.0e-3", "step_s: 0", 10, "'simulation.step_s' must be a positive number (> 0), not '0'");
  expect_refused(kBeam, "step_s: 1.0e-3", "step_s: 1", 10,
                 "'simulation.step_s' must be at most 'simulation.duration_s' (default 10 s)");
  expect_refused(kBeam, "loss_scale_m: 1.0e-3", "loss_scale_m: 0", 11,
                 "'fit.loss_scale_m' must be a positive number (> 0), not '0'");
  expect_refused(kBeam, "max_iterations: 20", "max_iterations: 0", 11,
                 "'fit.max_iterations' must be a whole number >= 1, not '0'");
}

TEST_F(YamlRanges, Plate) {
  expect_refused(kPlate, "width_m: 0.204", "width_m: 0", 3, "'plate.width_m' must be a positive number (> 0), not '0'");
  expect_refused(kPlate, "thickness_m: 0.0004", "thickness_m: -1e-4", 4,
                 "'plate.thickness_m' must be a positive number (> 0), not '-1e-4'");
  expect_refused(kPlate, "poisson_ratio: 0.3", "poisson_ratio: 0.5", 7,
                 "'plate.poisson_ratio' must be a number in (-1, 0.5), not '0.5'");
  expect_refused(kPlate, "mesh: [2, 1]", "mesh: [0, 1]", 8,
                 "'plate.mesh' must be two whole numbers in [1, 64] (elements along the length, across the width), "
                 "not [0, 1]");
  expect_refused(kPlate, "mass_kg: 0.4", "mass_kg: 0", 9, "'tip_body.mass_kg' must be a positive number (> 0), not '0'");
}

}  // namespace
}  // namespace flexid::testing
