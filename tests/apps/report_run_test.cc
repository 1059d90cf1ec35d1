// flexid run end to end on the bundled small-amplitude sample: the files, the recovered E and alpha
// against the clip's truth.yaml (the values it was rendered with), and a failing stage: earlier
// files kept, the report shows the failure, exit code 2 with one line.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class Run : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flexid_run_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int run(const std::string& experiment) {
    const std::string cmd = std::string(FLEXID_BINARY) + " run " + (sample_ / "small_release.avi").string() +
                            " --experiment " + experiment + " --calibration " +
                            (sample_ / "calibration.yaml").string() + " --out " + (dir_ / "out").string() + " 2>" +
                            (dir_ / "err.txt").string();
    return WEXITSTATUS(std::system(cmd.c_str()));
  }
  fs::path dir_;
  const fs::path sample_ = fs::path(FLEXID_SOURCE_DIR) / "videos" / "small_release";
};

// truth.yaml: E 200 GPa, alpha 0.2 1/s. Asked: E within 0.5 % and alpha within 10 % (the acceptance
// bars); on this clip both land within 0.01 %.
TEST_F(Run, RecoversTheSmallReleaseTruth) {
  if (std::getenv("FLEXID_SANITIZED")) GTEST_SKIP() << "a whole tracked and fitted clip: Release only";
  ASSERT_EQ(run((sample_ / "experiment.yaml").string()), 0) << slurp(dir_ / "err.txt");
  for (const char* f : {"track.csv", "identify.json", "fit.json", "trace.csv", "report.html"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  const std::string err = slurp(dir_ / "err.txt");
  for (const char* stage : {"[1/4] track ok", "[2/4] identify ok", "[3/4] fit ok", "[4/4] writing the report"})
    EXPECT_NE(err.find(stage), std::string::npos) << stage;
  // The page states the footage's rate and how to reproduce the run.
  const std::string html = slurp(dir_ / "out" / "report.html");
  const std::string video = (sample_ / "small_release.avi").string();
  EXPECT_NE(html.find("<tr><td>how to reproduce</td><td><code>flexid run " + video + " --experiment " +
                      (sample_ / "experiment.yaml").string() + " --calibration " +
                      (sample_ / "calibration.yaml").string() + " --out " + (dir_ / "out").string() + "</code>"),
            std::string::npos);
  EXPECT_NE(html.find("frames/s: the file's header (container)</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>made by</td><td><code>flexid run " + video), std::string::npos);
  const nlohmann::json fit = nlohmann::json::parse(slurp(dir_ / "out" / "fit.json"));
  EXPECT_NEAR(fit["youngs_modulus_pa"].get<double>(), 2.0e11, 0.005 * 2.0e11);
  EXPECT_NEAR(fit["alpha_per_s"].get<double>(), 0.2, 0.1 * 0.2);
}

TEST_F(Run, AFailingStageKeepsTheEarlierFilesAndExitsTwo) {
  // A tip force as the initial shape, but no tip force given: the experiment is refused, so identify
  // (the first stage to read it) fails; track has already written its file.
  std::string text = slurp(sample_ / "experiment.yaml");
  const std::string from = "tip_force_n: [0.0, 0.005]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "tip_force_newton: [0.0, 0.005]");
  std::ofstream(dir_ / "bad.yaml") << text;
  EXPECT_EQ(run((dir_ / "bad.yaml").string()), 2);
  const std::string err = slurp(dir_ / "err.txt");
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  EXPECT_NE(last.find("the identify stage failed"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "track.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "identify.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "fit.json"));
  const std::string html = slurp(dir_ / "out" / "report.html");
  EXPECT_NE(html.find("<tr class=\"failed\" data-stage=\"identify\"><td>identify</td><td class=\"state\">failed</td>"),
            std::string::npos);
  EXPECT_NE(html.find("tip_force_newton"), std::string::npos) << "the error is on the page";
  EXPECT_NE(html.find("<tr class=\"notrun\" data-stage=\"fit\"><td>fit</td><td class=\"state\">not run</td>"),
            std::string::npos);
}

}  // namespace
