// The report with and without its charting library (ReportInput::charts): without it the page
// inlines every figure's PNG copy and says why; with it the scripts are inlined and no PNG stands
// in for a figure.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "report/report.h"

namespace {

namespace fs = std::filesystem;
using flexid::app::report::ChartLibrary;
using flexid::app::report::ReportInput;
using flexid::app::report::ReportOutput;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool have(const std::string& program) { return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0; }

std::vector<unsigned char> base64_decode(const std::string& s) {
  std::vector<unsigned char> out;
  unsigned v = 0;
  int bits = 0;
  for (char c : s) {
    int d;
    if (c >= 'A' && c <= 'Z') d = c - 'A';
    else if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
    else if (c >= '0' && c <= '9') d = c - '0' + 52;
    else if (c == '+') d = 62;
    else if (c == '/') d = 63;
    else break;  // '=' padding ends it
    v = (v << 6) | static_cast<unsigned>(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((v >> bits) & 0xff));
    }
  }
  return out;
}

// The figure ids in the page's FLEXID_SPECS.
std::vector<std::string> figure_ids(const std::string& html) {
  const std::string start = "const FLEXID_SPECS = ";
  const size_t a = html.find(start), b = html.find(";\nconst FLEXID_PNG_FALLBACK", a);
  std::vector<std::string> ids;
  if (a == std::string::npos || b == std::string::npos) return ids;
  const nlohmann::json specs = nlohmann::json::parse(html.substr(a + start.size(), b - a - start.size()));
  for (const auto& [id, spec] : specs.items()) ids.push_back(id);
  return ids;
}

// One figure's box on the page.
std::string box(const std::string& html, const std::string& id) {
  const size_t a = html.find("<div class=\"fig\" id=\"box-" + id + "\">");
  if (a == std::string::npos) return "";
  return html.substr(a, html.find("</p></div>", a) - a);
}

class ReportCharts : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flexid_report_charts_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // 3 s of a 2.5 Hz decaying oscillation at 100 frames/s, the fit 1 % off in y.
    std::ofstream tr(dir_ / "track.csv"), tc(dir_ / "trace.csv");
    tr << "frame,t_s,u_px,v_px,x_m,y_m,quality\n";
    tc << "t_s,x_m,y_m,x_fit_m,y_fit_m\n";
    for (int k = 0; k < 300; ++k) {
      const double t = k / 100.0, y = -0.02 * std::exp(-0.3 * t) * std::cos(2 * M_PI * 2.5 * t), x = 0.399;
      char line[200];
      std::snprintf(line, sizeof line, "%d,%.4f,%.4f,%.4f,%.6e,%.6e,0.95\n", k, t, 20 + x / 2.5e-3, 30 - y / 2.5e-3, x, y);
      tr << line;
      std::snprintf(line, sizeof line, "%.4f,%.6e,%.6e,%.6e,%.6e\n", t, x, y, x, 1.01 * y);
      tc << line;
    }
    std::ofstream(dir_ / "identify.json") << R"({"signal": "y_m", "modes": [{"f_hz": 2.5, "zeta": 0.019}]})";
    in_.out_dir = dir_.string();
    in_.track_csv = (dir_ / "track.csv").string();
    in_.identify_json = (dir_ / "identify.json").string();
    in_.trace_csv = (dir_ / "trace.csv").string();
    // Two straight shapes by hand (no footage: drawn on white).
    in_.shapes.description = "two lines for the test";
    in_.shapes.instants = {{0.0, "t = 0.000 s", {{{20, 30}, {180, 30}}}}, {0.2, "t = 0.200 s", {{{20, 30}, {180, 50}}}}};
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  ReportInput in_;
};

// (b) No charting library: its reason on the page, every figure's PNG inlined in its box.
TEST_F(ReportCharts, WithoutTheLibraryThePageShowsThePngsAndWhy) {
  in_.charts = ChartLibrary{"", "", "", "npm was not found when flexid was built (a test)"};
  const ReportOutput out = flexid::app::report::write_report(in_);
  const std::string html = slurp(out.html);
  EXPECT_NE(html.find("Interactive figures unavailable: npm was not found when flexid was built (a test)."),
            std::string::npos);
  EXPECT_NE(html.find("const FLEXID_PNG_FALLBACK = true;"), std::string::npos);
  EXPECT_NE(html.find("<script>\n\n</script>"), std::string::npos) << "the library's script element is empty";
  const std::vector<std::string> ids = figure_ids(html);
  EXPECT_EQ(ids, (std::vector<std::string>{"fig-decay", "fig-path-plane", "fig-path-time", "fig-shapes", "fig-spectrum"}));
  EXPECT_EQ(out.figures, 5);
  const bool gnuplot = have("gnuplot");
  for (const std::string& id : ids) {
    const std::string b = box(html, id);
    ASSERT_FALSE(b.empty()) << id;
    const size_t href = b.find("<a href=\"figures/");
    ASSERT_NE(href, std::string::npos) << id;
    const std::string png = b.substr(href + 17, b.find('"', href + 17) - href - 17);
    const std::string src = "<img class=\"png-figure\" alt=\"";
    if (!gnuplot && id != "fig-shapes") {  // only Fig. 6 is drawn without gnuplot (OpenCV)
      EXPECT_NE(b.find("No PNG copy of this figure"), std::string::npos) << id;
      continue;
    }
    const size_t img = b.find(src);
    ASSERT_NE(img, std::string::npos) << id << ": no PNG inlined";
    const std::string uri = "data:image/png;base64,";
    const size_t data = b.find(uri, img);
    ASSERT_NE(data, std::string::npos) << id;
    const size_t end = b.find('"', data);
    const cv::Mat shown = cv::imdecode(base64_decode(b.substr(data + uri.size(), end - data - uri.size())), cv::IMREAD_COLOR);
    const cv::Mat file = cv::imread((dir_ / "figures" / png).string());
    ASSERT_FALSE(shown.empty()) << id << ": the inlined PNG does not decode";
    ASSERT_FALSE(file.empty()) << png;
    EXPECT_EQ(shown.size(), file.size()) << id;
    EXPECT_EQ(cv::norm(shown, file, cv::NORM_INF), 0.0) << id << ": the inlined PNG is not figures/" << png;
  }
}

// (c) The library this build fetched: inlined whole, no PNG in place of a figure, no fallback note.
TEST_F(ReportCharts, WithTheLibraryItsScriptsAreInlined) {
  const ChartLibrary lib = flexid::app::report::chart_library();
  if (lib.script.empty()) GTEST_SKIP() << "this build has no charting library: " << lib.problem;
  in_.charts = lib;
  const ReportOutput out = flexid::app::report::write_report(in_);
  const std::string html = slurp(out.html);
  EXPECT_NE(html.find("<script>\n" + lib.script + "\n</script>"), std::string::npos) << "the scripts are inlined whole";
  EXPECT_NE(html.find(lib.names), std::string::npos);
  EXPECT_NE(html.find("const FLEXID_PNG_FALLBACK = false;"), std::string::npos);
  EXPECT_EQ(html.find("Interactive figures unavailable"), std::string::npos);
  EXPECT_EQ(html.find("<img class=\"png-figure\""), std::string::npos);
  EXPECT_EQ(html.find("No PNG copy of this figure"), std::string::npos);
  EXPECT_EQ(out.figures, 5);
}

}  // namespace
