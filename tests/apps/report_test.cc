// The report end to end: stage files with known numbers in, report.html out; the numbers are on the
// page, a stage without a file is not run and an unreadable one failed, PNG copies exist, and
// headless Chromium renders every figure without a script error and with ink in each figure's
// screenshot, the notes inside their rows, a pixel signal's axes in px and "not run" in grey.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int sh(const std::string& cmd) { return WEXITSTATUS(std::system(cmd.c_str())); }

bool have(const std::string& program) { return sh("command -v " + program + " >/dev/null 2>&1") == 0; }

class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flexid_report_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "run");
    // A damped oscillation of the marker: f = 2.5 Hz, decay 0.3 1/s, 4 s at 100 frames/s; frames
    // 50..59 lost.
    const double f = 2.5, sigma = 0.3;
    std::ofstream tr(dir_ / "run" / "track.csv"), tc(dir_ / "run" / "trace.csv");
    tr << "frame,t_s,u_px,v_px,x_m,y_m,quality\n";
    tc << "t_s,x_m,y_m,x_fit_m,y_fit_m\n";
    for (int k = 0; k < 400; ++k) {
      const double t = k / 100.0;
      const double y = -0.02 * std::exp(-sigma * t) * std::cos(2 * M_PI * f * t) - 0.01;
      const double x = 0.399 + 0.001 * std::cos(4 * M_PI * f * t);
      char line[200];
      if (k >= 50 && k < 60) {
        std::snprintf(line, sizeof line, "%d,%.4f,,,,,0\n", k, t);
      } else {
        std::snprintf(line, sizeof line, "%d,%.4f,%.4f,%.4f,%.6e,%.6e,0.95\n", k, t, 20 + x / 2.5e-3, 30 - y / 2.5e-3,
                      x, y);
      }
      tr << line;
      std::snprintf(line, sizeof line, "%.4f,%.6e,%.6e,%.6e,%.6e\n", t, x, y, x + 1e-5, y * 1.01);
      tc << line;
    }
    std::ofstream(dir_ / "run" / "identify.json")
        << R"({"signal": "y_m", "samples": 390, "sample_rate_hz": 100.0, "unknown_key": {"a": 1},
 "modes": [{"f_hz": 2.5003, "f_std_hz": 0.0021, "omega_rad_s": 15.71, "zeta": 0.019098, "zeta_std": 0.0007,
            "log_decrement": 0.12, "decay_rate_per_s": 0.3},
           {"f_hz": 15.67, "omega_rad_s": 98.4, "zeta": 0.0041}],
 "youngs_modulus_pa": 1.9876e11, "youngs_modulus_std_pa": 2.0e9,
 "rayleigh": {"alpha_per_s": 0.5432, "beta_s": 3.1e-5}})";
    std::ofstream(dir_ / "run" / "fit.json")
        << R"({"youngs_modulus_pa": 2.0034e11, "youngs_modulus_std_pa": 1.0e8, "alpha_per_s": 0.6071,
 "alpha_std_per_s": 0.0012, "time_shift_s": 0.0, "rms_residual_m": 1.2e-4, "iterations": 9, "converged": true,
 "termination": "CONVERGENCE"})";
    std::ofstream(dir_ / "exp.yaml") << R"(beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.002}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  elements: 4
tip_body: {mass_kg: 0.005}
damping: {alpha_per_s: 0.6}
simulation: {duration_s: 1.0, step_s: 1.0e-3}
)";
    std::ofstream(dir_ / "cal.yaml") << "origin_px: [20.0, 30.0]\nmetres_per_px: 2.5e-3\nx_axis_deg: 0.0\n";
    // Footage for the shapes figure: a few frames of the synthetic camera.
    const std::string synth = std::string(FLEXID_BINARY) + " synth " + (dir_ / "exp.yaml").string() +
                              " --calibration " + (dir_ / "cal.yaml").string() + " -o " + (dir_ / "video/").string() +
                              " --fps 100 --width 200 --height 120 --duration-s 0.05 -q";
    ASSERT_EQ(sh(synth), 0);
  }
  void TearDown() override { fs::remove_all(dir_); }
  int report(const std::string& extra = "") {
    return sh(std::string(FLEXID_BINARY) + " report " + (dir_ / "run").string() + " --experiment " +
              (dir_ / "exp.yaml").string() + " --calibration " + (dir_ / "cal.yaml").string() + " --video " +
              (dir_ / "video").string() + " " + extra + " >/dev/null 2>" + (dir_ / "err.txt").string());
  }
  // Headless Chromium with a fresh profile; returns its exit code.
  int chromium(const std::string& what, const std::string& url) {
    const fs::path profile = dir_ / ("profile" + std::to_string(runs_++));
    return sh("timeout 90 chromium --headless --no-sandbox --disable-gpu --no-first-run "
              "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
              profile.string() + " --virtual-time-budget=20000 " + what + " '" + url + "' 2>/dev/null");
  }
  fs::path dir_;
  int runs_ = 0;
};

TEST_F(Report, TablesCarryTheStageNumbers) {
  ASSERT_EQ(report("--truth " + (dir_ / "exp.yaml").string()), 0) << slurp(dir_ / "err.txt");
  const std::string html = slurp(dir_ / "run" / "report.html");
  // The inputs' numbers, as the table prints them (6 significant digits, std 2).
  for (const std::string s : {"198.76 &plusmn; 2", "200.34 &plusmn; 0.1", "0.5432", "0.6071 &plusmn; 0.0012",
                              "3.1e-05", "2.5003 &plusmn; 0.0021", "15.67", "0.019098 &plusmn; 0.0007", "0.0041",
                              "0.12</td>", "CONVERGENCE", "after 9 iterations",
                              "400 frames, 390 found, 10 lost (2.5 %)", "+0.170 %", "+1.183 %"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
  EXPECT_NE(html.find("vega-lite 6.4.1"), std::string::npos) << "the charting library is inlined";
  EXPECT_EQ(html.find("src=\"http"), std::string::npos) << "nothing loaded from outside";
  if (have("gnuplot"))
    for (const char* png : {"fig8_path_time.png", "fig3_spectrum.png", "fig12_decay.png", "fig10_path_plane.png"}) {
      const cv::Mat img = cv::imread((dir_ / "run" / "figures" / png).string());
      EXPECT_FALSE(img.empty()) << png;
    }
  else
    EXPECT_NE(html.find("gnuplot is not installed"), std::string::npos);
  EXPECT_FALSE(cv::imread((dir_ / "run" / "figures" / "fig6_shapes.png").string()).empty());
}

// A stage file absent from DIR is a stage that did not run (grey, "not run", never "failed"); a
// file given that cannot be read is a failure with its reason.
TEST_F(Report, AMissingStageIsNotRunAndABadFileFailed) {
  fs::remove(dir_ / "run" / "fit.json");
  fs::remove(dir_ / "run" / "trace.csv");
  ASSERT_EQ(report(), 0) << slurp(dir_ / "err.txt");
  const std::string html = slurp(dir_ / "run" / "report.html");
  EXPECT_NE(html.find("<tr class=\"notrun\" data-stage=\"fit\"><td>fit</td><td class=\"state\">not run</td>"),
            std::string::npos);
  EXPECT_NE(html.find("no fit.json in " + (dir_ / "run").string()), std::string::npos);
  EXPECT_EQ(html.find("cannot be opened"), std::string::npos);
  EXPECT_EQ(html.find("<tr class=\"failed\""), std::string::npos);
  EXPECT_NE(html.find("no fit trace"), std::string::npos);
  // The track alone still gives its figures.
  EXPECT_NE(html.find("id=\"fig-spectrum\""), std::string::npos);

  std::ofstream(dir_ / "bad.json") << "{ not json";
  ASSERT_EQ(report("--fit " + (dir_ / "bad.json").string()), 0) << slurp(dir_ / "err.txt");
  const std::string bad = slurp(dir_ / "run" / "report.html");
  EXPECT_NE(bad.find("<tr class=\"failed\" data-stage=\"fit\"><td>fit</td><td class=\"state\">failed</td>"),
            std::string::npos);
  EXPECT_NE(bad.find("bad.json: is not valid JSON"), std::string::npos);
}

// Every figure renders in a real browser: the page reports as many rendered views as figures and
// no script error, and each figure's area of a screenshot holds coloured ink (the data lines).
TEST_F(Report, ChromiumRendersEveryFigure) {
  if (std::getenv("FLEXID_SANITIZED")) GTEST_SKIP() << "Chromium is too slow beside the sanitizers; Release runs it";
  ASSERT_TRUE(have("chromium")) << "headless Chromium is needed (scripts/setup.sh installs Debian's chromium)";
  ASSERT_EQ(report(), 0) << slurp(dir_ / "err.txt");
  const std::string url = "file://" + (dir_ / "run" / "report.html").string();
  const std::string window = "--window-size=1100,5000 --hide-scrollbars ";
  ASSERT_EQ(chromium(window + "--dump-dom > " + (dir_ / "dom.html").string(), url), 0);
  const std::string dom = slurp(dir_ / "dom.html");
  EXPECT_NE(dom.find("data-plots-expected=\"5\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-plots-rendered=\"5\""), std::string::npos);
  EXPECT_NE(dom.find("data-script-errors=\"0\""), std::string::npos);
  EXPECT_NE(dom.find("<pre id=\"script-errors\"></pre>"), std::string::npos);
  const size_t at = dom.find("data-layout=\"");
  ASSERT_NE(at, std::string::npos);
  const std::string layout = dom.substr(at + 13, dom.find('"', at + 13) - at - 13);
  const fs::path shot = dir_ / "shot.png";
  ASSERT_EQ(chromium(window + "--screenshot=" + shot.string(), url), 0);
  const cv::Mat img = cv::imread(shot.string());
  ASSERT_FALSE(img.empty());
  int figures = 0;
  std::stringstream ls(layout);
  std::string item;
  while (std::getline(ls, item, ';')) {
    const std::string id = item.substr(0, item.find(':'));
    int x = 0, y = 0, w = 0, h = 0;
    ASSERT_EQ(std::sscanf(item.c_str() + id.size() + 1, "%d,%d,%d,%d", &x, &y, &w, &h), 4) << item;
    const cv::Rect r = cv::Rect(x, y, w, h) & cv::Rect(0, 0, img.cols, img.rows);
    ASSERT_GT(r.area(), 100 * 100) << id << " is not on the screenshot: " << item;
    // Ink: saturated pixels (the data lines are coloured; axes, text and footage are grey).
    int ink = 0;
    for (int yy = r.y; yy < r.y + r.height; ++yy)
      for (int xx = r.x; xx < r.x + r.width; ++xx) {
        const cv::Vec3b p = img.at<cv::Vec3b>(yy, xx);
        const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
        ink += hi - lo > 80;
      }
    EXPECT_GT(ink, 300) << id << ": the figure's area of the screenshot has no plotted data";
    ++figures;
  }
  EXPECT_EQ(figures, 5);
}

// What a reader sees, in a real browser: each warning's note is visible inside its own row of the
// parameter table (a warning pale yellow, "untrusted" pale red), a pixel signal's axes say px, and a
// stage that was not run reads "not run" in grey.
TEST_F(Report, ChromiumShowsTheNotesBesideTheirRowsPixelsAndNotRun) {
  if (std::getenv("FLEXID_SANITIZED")) GTEST_SKIP() << "Chromium is too slow beside the sanitizers; Release runs it";
  ASSERT_TRUE(have("chromium")) << "headless Chromium is needed (scripts/setup.sh installs Debian's chromium)";
  // The track without world coordinates (tracked without a calibration); identify on v_px.
  fs::create_directories(dir_ / "px");
  {
    std::ifstream in(dir_ / "run" / "track.csv");
    std::ofstream out(dir_ / "px" / "track.csv");
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line)) {  // frame,t_s,u_px,v_px,x_m,y_m,quality: empty x_m, y_m
      std::vector<std::string> c;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
      out << c[0] << "," << c[1] << "," << c[2] << "," << c[3] << ",,," << c[6] << "\n";
    }
  }
  std::ofstream(dir_ / "px" / "identify.json") << R"({"signal": "v_px",
 "modes": [{"f_hz": 2.5003, "zeta": 0.019, "zeta_std": 0.0007, "decay_rate_per_s": 0.3,
            "peak_decrement": {"sliding_windows": {"cycles_per_window": 4, "amplitude": [8.0, 6.0, 4.0],
                                                    "zeta": [0.020, 0.019, 0.018], "zeta_std": [0.001, 0.001, 0.001]}}},
           {"f_hz": 5.0006, "zeta": 0.01, "harmonic_of": 1, "harmonic_order": 2, "possible_harmonic": true}],
 "youngs_modulus_pa": 1.9876e11,
 "warnings": [{"code": "harmonic", "severity": "warning", "text": "the 5 Hz peak is 2 x f1", "concerns": "modes[1]"},
              {"code": "density_guess", "severity": "untrusted", "text": "E rests on a guessed density",
               "concerns": "youngs_modulus_pa"}]})";
  const std::string cmd = std::string(FLEXID_BINARY) + " report --track " + (dir_ / "px" / "track.csv").string() +
                          " --identify " + (dir_ / "px" / "identify.json").string() + " --out " +
                          (dir_ / "px").string() + " >/dev/null 2>" + (dir_ / "err.txt").string();
  ASSERT_EQ(sh(cmd), 0) << slurp(dir_ / "err.txt");
  ASSERT_EQ(chromium("--window-size=1100,3000 --dump-dom > " + (dir_ / "dom.html").string(),
                     "file://" + (dir_ / "px" / "report.html").string()),
            0);
  const std::string dom = slurp(dir_ / "dom.html");
  EXPECT_NE(dom.find("data-script-errors=\"0\""), std::string::npos);
  auto attribute = [&](const std::string& name) {
    const size_t at = dom.find(name + "=\"");
    return at == std::string::npos ? std::string() : dom.substr(at + name.size() + 2, dom.find('"', at + name.size() + 2) - at - name.size() - 2);
  };
  // data-noted-rows: label|row top|row bottom|note top|note bottom|note width|visibility|background.
  std::map<std::string, std::vector<std::string>> rows;
  std::stringstream rs(attribute("data-noted-rows"));
  for (std::string item; std::getline(rs, item, ';');) {
    std::vector<std::string> f;
    std::stringstream fs_(item);
    for (std::string x; std::getline(fs_, x, '|');) f.push_back(x);
    ASSERT_EQ(f.size(), 8u) << item;
    rows[f[0]] = f;
  }
  const std::map<std::string, std::string> colour = {{"2 \u00d7 f1 (harmonic)", "rgb(255,246,214)"},
                                                     {"E (Young's modulus)", "rgb(253,226,226)"}};
  for (const auto& [label, background] : colour) {
    ASSERT_TRUE(rows.count(label)) << label << " in " << attribute("data-noted-rows");
    const std::vector<std::string>& f = rows[label];
    EXPECT_GE(std::stoi(f[3]), std::stoi(f[1])) << label << ": the note starts inside its row";
    EXPECT_LE(std::stoi(f[4]), std::stoi(f[2])) << label << ": the note ends inside its row";
    EXPECT_GT(std::stoi(f[5]), 100) << label << ": the note has width";
    EXPECT_EQ(f[6], "visible") << label;
    EXPECT_EQ(f[7], background) << label;
  }
  // data-stage-states: stage|state text|colour; not run is grey (#888), never red.
  const std::string states = attribute("data-stage-states");
  EXPECT_NE(states.find("identify|ok|rgb(23,97,23)"), std::string::npos) << states;
  EXPECT_NE(states.find("fit|not run|rgb(136,136,136)"), std::string::npos) << states;
  // The rendered axes of the pixel signal say px, none says mm.
  for (const char* title : {">amplitude [px]</text>", ">v_px - mean [px]</text>", ">u [px]</text>"})
    EXPECT_NE(dom.find(title), std::string::npos) << title;
  EXPECT_EQ(dom.find("[mm]</text>"), std::string::npos);
}

}  // namespace
