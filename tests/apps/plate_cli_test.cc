// flexid simulate on a plate experiment.yaml: SIM.csv with a z_m column, the sample file reads, bad
// plate keys are one-line errors with exit code 2 and no output file.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "experiment_yaml.h"

namespace {

std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("flexid_plate_cli_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::create_directories(d);
  return d;
}

int run(const std::string& args, std::string* err) {
  const std::string errfile = (temp_dir("err") / "stderr").string();
  const int status = std::system((std::string(FLEXID_BINARY) + " " + args + " 2>" + errfile + " >/dev/null").c_str());
  std::ifstream in(errfile);
  err->assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return WEXITSTATUS(status);
}

const char* kShortPlate = R"(plate:
  length_m: 0.4
  width_m: 0.204
  thickness_m: 0.0004
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  poisson_ratio: 0.3
  mesh: [2, 1]
tip_body: {mass_kg: 0.4}
initial: {shape: static_tip_force, tip_force_n: [0.0, -0.5, 0.05]}
simulation: {duration_s: 0.02, step_s: 1.0e-3}
)";

TEST(PlateCli, SimulateWritesTheThreeDimensionalPath) {
  const auto dir = temp_dir("sim");
  std::ofstream(dir / "plate.yaml") << kShortPlate;
  std::string err;
  ASSERT_EQ(run("simulate " + (dir / "plate.yaml").string() + " -o " + (dir / "SIM.csv").string(), &err), 0) << err;
  std::ifstream in(dir / "SIM.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s");
  int rows = 0;
  double x = 0, y = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (rows == 1) std::sscanf(line.c_str(), "%*f,%lf,%lf", &x, &y);
  }
  EXPECT_EQ(rows, 21);  // t = 0 and 20 steps
  // The tip sags under 3.9 N of tip weight + 0.5 N: well below the clamp, short of the length.
  EXPECT_LT(y, -0.1);
  EXPECT_GT(x, 0.1);
  EXPECT_LT(x, 0.4);
}

TEST(PlateCli, SampleExperimentReads) {
  const flexid::app::ExperimentFile file =
      flexid::app::read_experiment_file(std::string(FLEXID_SOURCE_DIR) + "/videos/plate/plate.yaml");
  ASSERT_TRUE(file.is_plate());
  const flexid::ancf::PlateExperiment& ex = std::get<flexid::ancf::PlateExperiment>(file.experiment);
  EXPECT_EQ(ex.structure.elements_x, 4);
  EXPECT_EQ(ex.structure.elements_y, 2);
  ASSERT_TRUE(ex.structure.tip_body.has_value());
  EXPECT_DOUBLE_EQ(ex.structure.tip_body->mass_kg, 0.4);
  EXPECT_DOUBLE_EQ(ex.structure.gravity_m_s2.y(), -9.81);
}

TEST(PlateCli, BadPlateKeyIsAOneLineError) {
  const auto dir = temp_dir("bad");
  std::string text = kShortPlate;
  text.replace(text.find("mesh:"), 5, "meshh:");
  std::ofstream(dir / "plate.yaml") << text;
  std::string err;
  EXPECT_EQ(run("simulate " + (dir / "plate.yaml").string() + " -o " + (dir / "SIM.csv").string(), &err), 2);
  EXPECT_NE(err.find("plate.meshh"), std::string::npos) << err;
  EXPECT_NE(err.find("mesh"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(std::filesystem::exists(dir / "SIM.csv"));
}

}  // namespace
