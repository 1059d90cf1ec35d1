// flexid batch, run as a user runs it: experiment folders made from videos/small_release (5 s of
// footage, about 4 s per run), one of them broken, through the Snakemake workflow with -j 2; the
// summary's numbers against each run's fit.json and identify.json; a re-run that runs nothing; an
// edited experiment.yaml that reruns that experiment only. Skipped when snakemake is not installed.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli_fixture.h"
#include "verb_batch.h"

namespace fs = std::filesystem;
using flexid::testing::Outcome;

namespace {

const fs::path kSample = fs::path(FLEXID_SOURCE_DIR) / "videos" / "small_release";

bool have_snakemake() { return std::system("command -v snakemake >/dev/null 2>&1 || test -x /usr/bin/snakemake") == 0; }

// RFC 4180 rows (the message may be quoted).
std::vector<std::vector<std::string>> read_rfc_csv(const std::string& path) {
  const std::string text = flexid::testing::slurp(path);
  std::vector<std::vector<std::string>> rows(1);
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      rows.back().push_back(cell);
      cell.clear();
      rows.emplace_back();
    } else {
      cell += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(flexid::testing::slurp(p)); }

class BatchTest : public flexid::testing::CliTest {
 protected:
  BatchTest() : CliTest("flexid_batch") {}
  // DIR/name: the sample's footage (a symlink), its calibration, its experiment.yaml with `edit`
  // replacing the first `from`.
  void experiment(const std::string& name, const std::string& from = "", const std::string& to = "") {
    const fs::path d = dir_ / "in" / name;
    fs::create_directories(d);
    fs::create_symlink(kSample / "small_release.avi", d / "small_release.avi");
    fs::copy_file(kSample / "calibration.yaml", d / "calibration.yaml");
    write_experiment(name, from, to);
  }
  void write_experiment(const std::string& name, const std::string& from, const std::string& to) {
    std::string yaml = flexid::testing::slurp(kSample / "experiment.yaml");
    if (!from.empty()) yaml.replace(yaml.find(from), from.size(), to);
    std::ofstream(dir_ / "in" / name / "experiment.yaml") << yaml;
  }
  fs::file_time_type mtime(const std::string& rel) const { return fs::last_write_time(dir_ / "out" / rel); }
  Outcome batch(const std::string& extra = "") { return run("batch " + p("in") + " --out " + p("out") + " " + extra); }
};

TEST_F(BatchTest, BadInputIsOneLineAndExitTwo) {
  Outcome o = run("batch " + p("missing") + " --out " + p("out"));
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(flexid::testing::lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("missing: no such folder"), std::string::npos) << o.err;

  fs::create_directories(dir_ / "in");
  o = batch();
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("holds no experiment folder"), std::string::npos) << o.err;

  fs::create_directories(dir_ / "in" / "x");
  o = run("batch " + p("in") + " --out " + p("out") + " -j 0");
  EXPECT_EQ(o.code, 2) << o.err;

  ::setenv("FLEXID_SNAKEMAKE", "/nonexistent/snakemake", 1);
  o = batch();
  ::unsetenv("FLEXID_SNAKEMAKE");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(flexid::testing::lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("/nonexistent/snakemake"), std::string::npos) << o.err;
}

// Folders that cannot be run fail with their reason, without flexid run: no footage, two cameras
// without one left.* and one right.*, no calibration, a bad fps file.
TEST_F(BatchTest, UnusableFoldersFailWithTheirReason) {
  if (!have_snakemake()) GTEST_SKIP() << "snakemake not installed";
  fs::create_directories(dir_ / "in" / "empty");
  fs::create_directories(dir_ / "in" / "stereo");
  std::ofstream(dir_ / "in" / "stereo" / "left.avi") << "x";
  std::ofstream(dir_ / "in" / "stereo" / "left.mkv") << "x";
  std::ofstream(dir_ / "in" / "stereo" / "right.avi") << "x";
  experiment("nocal");
  fs::remove(dir_ / "in" / "nocal" / "calibration.yaml");
  experiment("badfps");
  std::ofstream(dir_ / "in" / "badfps" / "fps") << "fast";
  const Outcome o = batch();
  EXPECT_EQ(o.code, 2) << o.err;
  const auto rows = read_rfc_csv(p("out/summary.csv"));
  ASSERT_EQ(rows.size(), 5u);
  std::map<std::string, std::vector<std::string>> by;
  for (size_t i = 1; i < rows.size(); ++i) by[rows[i][0]] = rows[i];
  for (const auto& [name, r] : by) {
    ASSERT_EQ(r.size(), 10u) << name;
    EXPECT_EQ(r[1], "failed") << name;
    for (int k = 2; k < 9; ++k) EXPECT_EQ(r[k], "") << name;
  }
  EXPECT_NE(by["empty"][9].find("no footage"), std::string::npos) << by["empty"][9];
  EXPECT_NE(by["stereo"][9].find("stereo footage needs one left.* and one right.*, not left.avi, left.mkv, right.avi"),
            std::string::npos)
      << by["stereo"][9];
  EXPECT_NE(by["nocal"][9].find("no calibration.yaml"), std::string::npos) << by["nocal"][9];
  EXPECT_NE(by["badfps"][9].find("not a positive number"), std::string::npos) << by["badfps"][9];
}

// A stereo folder (left.*, right.*, a two-camera calibration, target_diameter_m) goes to `flexid run
// LEFT RIGHT --target-diameter-m D`: here footage that cannot be read, so the track stage fails on
// camera 1's file, and the status keeps the command.
TEST_F(BatchTest, StereoFolderRunsBothCameras) {
  if (!have_snakemake()) GTEST_SKIP() << "snakemake not installed";
  const fs::path in = dir_ / "in" / "pair", sample = fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate_stereo";
  fs::create_directories(in);
  std::ofstream(in / "left.avi") << "x";
  std::ofstream(in / "right.avi") << "x";
  for (const char* f : {"experiment.yaml", "calibration.yaml"}) fs::copy_file(sample / f, in / f);
  std::ofstream(in / "target_diameter_m") << "0.02\n";
  const Outcome o = batch();
  EXPECT_EQ(o.code, 2) << o.err;
  const nlohmann::json status = read_json(dir_ / "out" / "pair" / "batch_status.json");
  const std::vector<std::string> command = status["command"].get<std::vector<std::string>>();
  ASSERT_GE(command.size(), 10u) << status.dump();
  EXPECT_EQ(command[1], "run");
  EXPECT_EQ(fs::path(command[2]).filename(), "left.avi");
  EXPECT_EQ(fs::path(command[3]).filename(), "right.avi");
  EXPECT_NE(std::find(command.begin(), command.end(), "--target-diameter-m"), command.end()) << status.dump();
  EXPECT_NE(status["message"].get<std::string>().find("the track stage failed"), std::string::npos) << status.dump();
}

// Three good experiments and one with a misspelt key, two at a time; then nothing to do; then the
// broken one repaired: only it runs again, and the batch ends with exit 0.
TEST_F(BatchTest, FourExperimentsOneBrokenResumable) {
  if (!have_snakemake()) GTEST_SKIP() << "snakemake not installed";
  // The sanitized build: one good experiment beside the broken one (each run is minutes there).
  const std::vector<std::string> good =
      std::getenv("FLEXID_SANITIZED") ? std::vector<std::string>{"a"} : std::vector<std::string>{"a", "b", "c"};
  const size_t n = good.size() + 1;
  for (const std::string& g : good) experiment(g);
  experiment("broken", "length_m", "lenght_m");
  Outcome o = batch("-j 2");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("1 experiment(s) failed: broken"), std::string::npos) << o.err;

  const std::string header =
      "name,status,youngs_modulus_pa,youngs_modulus_std_pa,alpha_per_s,alpha_std_per_s,f1_hz,zeta1,"
      "rms_residual_m,message\n";
  EXPECT_EQ(flexid::testing::slurp(p("out/summary.csv")).substr(0, header.size()), header);
  auto rows = read_rfc_csv(p("out/summary.csv"));
  ASSERT_EQ(rows.size(), n + 1);
  std::map<std::string, std::vector<std::string>> by;
  for (size_t i = 1; i < rows.size(); ++i) by[rows[i][0]] = rows[i];
  for (const std::string& g : good) {
    const auto& r = by[g];
    ASSERT_EQ(r.size(), 10u) << g;
    EXPECT_EQ(r[1], "ok") << r[0];
    EXPECT_EQ(r[9], "") << r[0];
    // The summary carries the run's own numbers (repr round-trips a double exactly).
    const nlohmann::json fit = read_json(dir_ / "out" / r[0] / "fit.json");
    const nlohmann::json id = read_json(dir_ / "out" / r[0] / "identify.json");
    EXPECT_EQ(std::stod(r[2]), fit["youngs_modulus_pa"].get<double>());
    EXPECT_EQ(std::stod(r[3]), fit["youngs_modulus_std_pa"].get<double>());
    EXPECT_EQ(std::stod(r[4]), fit["alpha_per_s"].get<double>());
    EXPECT_EQ(std::stod(r[5]), fit["alpha_std_per_s"].get<double>());
    EXPECT_EQ(std::stod(r[8]), fit["rms_residual_m"].get<double>());
    ASSERT_FALSE(id["modes"][0].value("possible_harmonic", false));
    EXPECT_EQ(std::stod(r[6]), id["modes"][0]["f_hz"].get<double>());
    EXPECT_EQ(std::stod(r[7]), id["modes"][0]["zeta"].get<double>());
    // Against the rendered truth (videos/README.md: E 200 GPa, alpha 0.2 1/s, f1 2.7293 Hz): 1 %, 5 %
    // and 0.5 %, well outside the fit's statistical std but tight enough to catch a wrong column.
    EXPECT_NEAR(std::stod(r[2]), 200e9, 2e9);
    EXPECT_NEAR(std::stod(r[4]), 0.2, 0.01);
    EXPECT_NEAR(std::stod(r[6]), 2.7293, 0.014);
    EXPECT_TRUE(fs::exists(dir_ / "out" / r[0] / "report.html"));
  }
  const auto& broken = by["broken"];
  ASSERT_EQ(broken.size(), 10u);
  EXPECT_EQ(broken[1], "failed");
  for (int k = 2; k < 9; ++k) EXPECT_EQ(broken[k], "");
  EXPECT_NE(broken[9].find("unknown key 'beam.lenght_m'"), std::string::npos) << broken[9];
  const std::string page = flexid::testing::slurp(p("out/summary.html"));
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_NE(page.find("lenght_m"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);  // self-contained: nothing to fetch or run

  std::vector<std::string> watched = {"summary.csv", "a/batch_status.json", "broken/batch_status.json"};
  for (const std::string& g : good) watched.push_back(g + "/fit.json");
  std::map<std::string, fs::file_time_type> before;
  for (const std::string& w : watched) before[w] = mtime(w);
  o = batch("-j 2");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("Nothing to be done"), std::string::npos) << o.err;
  for (const std::string& w : watched) EXPECT_EQ(mtime(w), before[w]) << w;
  // The sanitized build stops here: the mended experiment's run is the same code as a's (minutes there).
  if (std::getenv("FLEXID_SANITIZED")) return;

  write_experiment("broken", "", "");
  o = batch("-j 2");
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find(std::to_string(n) + " ok, 0 untrusted, 0 failed"), std::string::npos) << o.err;
  for (const std::string& w : watched) {
    if (w != "summary.csv" && w != "broken/batch_status.json") {
      EXPECT_EQ(mtime(w), before[w]) << w;
    }
  }
  EXPECT_NE(mtime("broken/batch_status.json"), before["broken/batch_status.json"]);
  rows = read_rfc_csv(p("out/summary.csv"));
  ASSERT_EQ(rows.size(), n + 1);
  by.clear();
  for (size_t i = 1; i < rows.size(); ++i) by[rows[i][0]] = rows[i];
  EXPECT_EQ(by["broken"][1], "ok");
  EXPECT_EQ(by["broken"][2], by["a"][2]);  // the same footage and experiment as a: the same E
}

// The summary of an untrusted run: its numbers and its reason; f1 and zeta1 from the first mode that
// is not a harmonic; a message with a comma quoted. batch_summary.py on hand-made files.
TEST_F(BatchTest, SummaryOfAnUntrustedRunKeepsItsNumbers) {
  const fs::path run_dir = dir_ / "out" / "u";
  fs::create_directories(run_dir);
  std::ofstream(run_dir / "batch_status.json")
      << R"({"name": "u", "exit_code": 3, "status": "untrusted", "message": "fit: alpha at a bound, E fine"})";
  std::ofstream(run_dir / "fit.json") << R"({"youngs_modulus_pa": 1.5e11, "youngs_modulus_std_pa": null,
      "alpha_per_s": 0.125, "alpha_std_per_s": 0.5, "rms_residual_m": 2.5e-5})";
  std::ofstream(run_dir / "identify.json")
      << R"({"modes": [{"f_hz": 3.0, "zeta": 0.5, "possible_harmonic": true}, {"f_hz": 4.25, "zeta": 0.0625}]})";
  const std::string cmd = "/usr/bin/python3 " + std::string(FLEXID_SOURCE_DIR) + "/workflow/batch_summary.py --csv " +
                          p("s.csv") + " --html " + p("s.html") + " " + (run_dir / "batch_status.json").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto rows = read_rfc_csv(p("s.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1], (std::vector<std::string>{"u", "untrusted", "150000000000.0", "", "0.125", "0.5", "4.25", "0.0625",
                                               "2.5e-05", "fit: alpha at a bound, E fine"}));
  EXPECT_NE(flexid::testing::slurp(p("s.csv")).find("\"fit: alpha at a bound, E fine\""), std::string::npos);

  // The verb's count of statuses: a quoted name with a comma, an untrusted row.
  std::ofstream(p("t.csv")) << "name,status,x\n\"a,b\",ok,1\nu,untrusted,2\nf,failed,\n";
  const flexid::app::BatchCounts n = flexid::app::read_summary_statuses(p("t.csv"));
  EXPECT_EQ(n.ok, 1);
  EXPECT_EQ(n.untrusted, 1);
  EXPECT_EQ(n.failed, 1);
  EXPECT_EQ(n.untrusted_names, std::vector<std::string>{"u"});
}

// The bundled beam samples (videos/), laid out with symlinks, two at a time: every one ok, the
// summary's E and alpha against each clip's truth.yaml (videos/README.md). Tolerances: E 0.1 % and
// alpha 5 % (the fits land within 0.03 %), f1 against the linearised modes 0.1 % (the large release
// swings beyond the linear range: 3 %, it runs at 1.06 Hz). The plate sample takes a minute of its
// own through `run` and is checked by PlateRun.DemoPlateRecoversTheBundledTruth; its batch row is in
// docs/batch.md.
TEST_F(BatchTest, BundledSamples) {
  if (!have_snakemake()) GTEST_SKIP() << "snakemake not installed";
  // The sanitized build checks the same code with the small experiments above.
  if (std::getenv("FLEXID_SANITIZED")) GTEST_SKIP() << "the bundled samples are checked in Release only";
  const fs::path videos = fs::path(FLEXID_SOURCE_DIR) / "videos";
  struct Truth { double alpha, f1, f1_tol; };
  const std::map<std::string, Truth> truth = {{"large_release", {0.02, 1.0917, 0.033}},
                                              {"small_release", {0.2, 2.7293, 0.003}},
                                              {"impact", {0.3, 2.7293, 0.003}}};
  for (const auto& [name, t] : truth) {
    fs::create_directories(dir_ / "in" / name);
    for (const std::string& f : {name + ".avi", std::string("experiment.yaml"), std::string("calibration.yaml")})
      fs::create_symlink(videos / name / f, dir_ / "in" / name / f);
  }
  const Outcome o = batch("-j 2");
  EXPECT_EQ(o.code, 0) << o.err;
  const auto rows = read_rfc_csv(p("out/summary.csv"));
  ASSERT_EQ(rows.size(), 4u);
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.size(), 10u);
    const Truth& t = truth.at(r[0]);
    EXPECT_EQ(r[1], "ok") << r[0] << ": " << r[9];
    const nlohmann::json fit = read_json(dir_ / "out" / r[0] / "fit.json");
    EXPECT_EQ(std::stod(r[2]), fit["youngs_modulus_pa"].get<double>()) << r[0];
    EXPECT_EQ(std::stod(r[4]), fit["alpha_per_s"].get<double>()) << r[0];
    EXPECT_NEAR(std::stod(r[2]), 200e9, 0.2e9) << r[0];
    EXPECT_NEAR(std::stod(r[4]), t.alpha, 0.05 * t.alpha) << r[0];
    if (t.f1 > 0) {
      EXPECT_NEAR(std::stod(r[6]), t.f1, t.f1_tol * t.f1) << r[0];
    }
  }
}

}  // namespace
