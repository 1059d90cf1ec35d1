// identify's free decays (identify.json `segments[]`) marked on the report's time plot of the track
// (Fig. 8): each span shaded, a line at its start and end coloured by its cause with a legend, in
// the page's Vega-Lite spec and in the PNG's gnuplot script. The reference is the hand-written
// identify.json below.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "report/report.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The page's spec of one figure.
json spec_of(const std::string& html, const std::string& id) {
  const std::string start = "const FLEXID_SPECS = ";
  const size_t a = html.find(start), b = html.find(";\nconst FLEXID_PNG_FALLBACK", a);
  if (a == std::string::npos || b == std::string::npos) return nullptr;
  const json specs = json::parse(html.substr(a + start.size(), b - a - start.size()));
  return specs.contains(id) ? specs[id] : json(nullptr);
}

class ReportSegments : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flexid_report_segments_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream tr(dir_ / "track.csv");
    tr << "frame,t_s,u_px,v_px,x_m,y_m,quality\n";
    for (int k = 0; k < 300; ++k) {
      const double t = k / 100.0, y = -0.02 * std::cos(2 * M_PI * 2.5 * t);
      char line[160];
      std::snprintf(line, sizeof line, "%d,%.4f,180,%.4f,0.4,%.6e,0.95\n", k, t, 30 - y / 2.5e-3, y);
      tr << line;
    }
    in_.out_dir = dir_.string();
    in_.track_csv = (dir_ / "track.csv").string();
    in_.identify_json = (dir_ / "identify.json").string();
    in_.charts = {};  // the specs are on the page without the library too
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  flexid::app::report::ReportInput in_;
};

TEST_F(ReportSegments, TimePlotMarksEachFreeDecayAndWhatEndedIt) {
  std::ofstream(dir_ / "identify.json") << R"({"signal": "y_m", "modes": [{"f_hz": 2.5, "zeta": 0.01}], "segments": [
      {"start_s": 0.25, "end_s": 1.75, "start": "release", "end": "noise floor", "headline": true, "samples": 151},
      {"start_s": 2.0, "end_s": 2.99, "start": "after an event", "end": "record end", "headline": false, "samples": 100},
      {"start_s": "bad", "end_s": 1.0}]})";
  const auto out = flexid::app::report::write_report(in_);
  const json spec = spec_of(slurp(out.html), "fig-path-time");
  ASSERT_TRUE(spec.is_object());
  const json& top = spec["vconcat"][0];
  ASSERT_TRUE(top.contains("layer")) << top.dump();
  const json& rect = top["layer"][0];
  const json& rule = top["layer"][1];
  EXPECT_EQ(rect["mark"]["type"], "rect");
  EXPECT_EQ(rule["mark"]["type"], "rule");
  // The two valid segments' spans (the third has no numeric start and is left out), exactly.
  const json& spans = rect["data"]["values"];
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0]["t0"], 0.25);
  EXPECT_EQ(spans[0]["t1"], 1.75);
  EXPECT_EQ(spans[1]["t0"], 2.0);
  EXPECT_EQ(spans[1]["t1"], 2.99);
  // A line at each start and end, named by its cause; the legend lists each cause once.
  const json& lines = rule["data"]["values"];
  ASSERT_EQ(lines.size(), 4u);
  const std::vector<std::pair<double, std::string>> expected = {
      {0.25, "start: release"}, {1.75, "end: noise floor"}, {2.0, "start: after an event"}, {2.99, "end: record end"}};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(lines[i]["t"], expected[i].first) << i;
    EXPECT_EQ(lines[i]["mark"], expected[i].second) << i;
  }
  const json& colour = rule["encoding"]["color"];
  EXPECT_EQ(colour["field"], "mark");
  EXPECT_EQ(colour["title"], "free decays (identify)");
  EXPECT_EQ(colour["scale"]["domain"], json({"start: release", "end: noise floor", "start: after an event", "end: record end"}));
  // The PNG's script draws the same spans and lines.
  const std::string gp = slurp(dir_ / "figures" / "figures.gp");
  EXPECT_NE(gp.find("set object 1 rect from 0.25, graph 0 to 1.75, graph 1"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set object 2 rect from 2, graph 0 to 2.99, graph 1"), std::string::npos);
  EXPECT_NE(gp.find("set label \"end: noise floor\" at 1.75, graph 0.04"), std::string::npos);
  EXPECT_NE(gp.find("set label \"start: after an event\" at 2, graph 0.96"), std::string::npos);
}

// Without segments (identify run with --window, or an older identify.json) the figure is the plain paths.
TEST_F(ReportSegments, NoSegmentsNoMarks) {
  std::ofstream(dir_ / "identify.json") << R"({"signal": "y_m", "modes": [{"f_hz": 2.5, "zeta": 0.01}]})";
  const auto out = flexid::app::report::write_report(in_);
  const json spec = spec_of(slurp(out.html), "fig-path-time");
  ASSERT_TRUE(spec.is_object());
  EXPECT_FALSE(spec["vconcat"][0].contains("layer"));
  EXPECT_EQ(spec["vconcat"][0]["mark"]["type"], "line");
  EXPECT_EQ(slurp(dir_ / "figures" / "figures.gp").find("set object"), std::string::npos);
}

}  // namespace
