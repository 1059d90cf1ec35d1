// The flexid binary's contract for bad input: one line on stderr naming the file, exit code 2,
// no output file.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace {

struct Result {
  int code;
  std::string err;
};

Result run(const std::string& args) {
  const std::string errfile = std::filesystem::temp_directory_path() / ("flexid_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(FLEXID_BINARY) + " " + args + " 2>" + errfile + " >/dev/null";
  const int status = std::system(cmd.c_str());
  std::ifstream in(errfile);
  std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(errfile);
  return {WEXITSTATUS(status), err};
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("flexid_cli_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::filesystem::path dir_;
};

const char* kExperiment = R"(beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  elements: 4
tip_body:
  mass_kg: 0.005
gravity_m_s2: 9.81
simulation: {duration_s: 0.05, step_s: 1.0e-3}
)";

TEST_F(Cli, HelpExitsZero) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("simulate --help").code, 0);
}

TEST_F(Cli, MissingFileIsOneLineExitTwo) {
  const std::string out = (dir_ / "x.csv").string();
  const Result r = run("simulate " + (dir_ / "no-such.yaml").string() + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no-such.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Cli, WrongKeyNamesTheKeyAndLine) {
  std::string text = kExperiment;
  text.replace(text.find("density_kg_m3"), 13, "density_kgm3");
  const std::string exp = write("bad.yaml", text);
  const std::string out = (dir_ / "y.csv").string();
  const Result r = run("simulate " + exp + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("density_kgm3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("density_kg_m3"), std::string::npos) << "suggests the right key: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Cli, NonNumberAndMissingKey) {
  std::string text = kExperiment;
  text.replace(text.find("7850"), 4, "steel");
  Result r = run("simulate " + write("nan.yaml", text));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("beam.density_kg_m3"), std::string::npos) << r.err;
  text = kExperiment;
  text.erase(text.find("  youngs_modulus_pa: 2.0e11\n"), 27);
  r = run("simulate " + write("missing.yaml", text));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing key 'beam.youngs_modulus_pa'"), std::string::npos) << r.err;
}

TEST_F(Cli, SimulateWritesTheMarkerPath) {
  const std::string exp = write("ok.yaml", kExperiment);
  const std::string out = (dir_ / "sim.csv").string();
  const Result r = run("simulate " + exp + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t_s,x_m,y_m", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 51);  // t = 0, 1 ms, ..., 50 ms
}

}  // namespace

namespace {
TEST(CliVerbs, UnknownVerbIsAnErrorEvenWithHelp) {
  EXPECT_EQ(run("no-such-verb --help").code, 2);
  EXPECT_EQ(run("no-such-verb").code, 2);
}
}  // namespace
