// The report of a plate: from a hand-made trace with z and pixel columns (known values), the plate's
// figures (x, y, z over time; the path in space as three projections; u, v in pixels) are on the
// page and in figures/, and what they plot is what the trace holds. Beam traces keep the beam's
// figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "report/report.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool have(const std::string& program) { return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0; }

// The page's figure specifications (the script's FLEXID_SPECS object).
json specs_of(const std::string& html) {
  const std::string start = "const FLEXID_SPECS = ";
  const size_t a = html.find(start);
  const size_t b = html.find(";\nconst FLEXID_PNG_FALLBACK", a);
  if (a == std::string::npos || b == std::string::npos) return json();
  return json::parse(html.substr(a + start.size(), b - a - start.size()));
}

// The values of `field` in the rows of series `series`, in order; NaN for null.
std::vector<double> column(const json& rows, const std::string& series, const std::string& field) {
  std::vector<double> v;
  for (const json& r : rows)
    if (r["series"] == series) v.push_back(r[field].is_null() ? NAN : r[field].get<double>());
  return v;
}

// Expected equal as doubles: NaN where `want` is NaN, else the same number.
void expect_same(const std::vector<double>& got, const std::vector<double>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < want.size(); ++i) {
    if (std::isnan(want[i]))
      EXPECT_TRUE(std::isnan(got[i])) << what << " row " << i << ": " << got[i];
    else
      EXPECT_DOUBLE_EQ(got[i], want[i]) << what << " row " << i;
  }
}

std::vector<double> times(const std::vector<double>& v, double s) {
  std::vector<double> o;
  for (double x : v) o.push_back(s * x);
  return o;
}

// The columns of a trace, written with 17 significant digits so that the page's numbers are
// exactly 1e3 times these (mm) or these (px).
struct Trace {
  std::map<std::string, std::vector<double>> col;
  std::vector<std::string> names;
  void write(const fs::path& file) const {
    std::ofstream o(file);
    for (size_t k = 0; k < names.size(); ++k) o << (k ? "," : "") << names[k];
    o << "\n";
    for (size_t i = 0; i < col.at("t_s").size(); ++i) {
      for (size_t k = 0; k < names.size(); ++k) {
        const double v = col.at(names[k])[i];
        char b[40] = "";
        if (!std::isnan(v)) std::snprintf(b, sizeof b, "%.17g", v);
        o << (k ? "," : "") << b;
      }
      o << "\n";
    }
  }
};

// 60 rows at 50 frames/s: a plate tip swinging in y and z, drifting in x; the fit a little off.
Trace plate_trace(bool with_z, bool with_pixels) {
  Trace tr;
  tr.names = {"t_s", "x_m", "y_m", "x_fit_m", "y_fit_m", "z_m", "z_fit_m"};
  if (with_pixels) tr.names.insert(tr.names.end(), {"u_px", "v_px", "u_fit_px", "v_fit_px"});
  for (int k = 0; k < 60; ++k) {
    const double t = k / 50.0, w = 2 * M_PI * 1.5;
    const double x = 0.2 - 0.0004 * std::cos(2 * w * t), y = -0.012 * std::cos(w * t), z = 0.004 * std::sin(w * t);
    tr.col["t_s"].push_back(t);
    tr.col["x_m"].push_back(x);
    tr.col["y_m"].push_back(y);
    tr.col["x_fit_m"].push_back(x + 2e-5);
    tr.col["y_fit_m"].push_back(0.98 * y);
    tr.col["z_m"].push_back(!with_z || (k >= 10 && k < 15) ? NAN : z);  // frames 10..14: z lost
    tr.col["z_fit_m"].push_back(1.03 * z);
    tr.col["u_px"].push_back(640 + 2500 * x);
    tr.col["v_px"].push_back(400 - 2500 * y);
    tr.col["u_fit_px"].push_back(640.5 + 2500 * x);
    tr.col["v_fit_px"].push_back(400 - 2450 * y);
  }
  return tr;
}

class ReportPlate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flexid_report_plate_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  flexid::app::report::ReportOutput report(const Trace& tr, const std::string& fit_json) {
    flexid::app::report::ReportInput in;
    in.out_dir = dir_.string();
    tr.write(dir_ / "trace.csv");
    in.trace_csv = (dir_ / "trace.csv").string();
    if (!fit_json.empty()) {
      std::ofstream(dir_ / "fit.json") << fit_json;
      in.fit_json = (dir_ / "fit.json").string();
    }
    const auto out = flexid::app::report::write_report(in);
    html_ = slurp(out.html);
    specs_ = specs_of(html_);
    return out;
  }
  fs::path dir_;
  std::string html_;
  json specs_;
};

const char* const kPlateFit =
    R"({"model": "plate", "dimensions": 3, "youngs_modulus_pa": 2.01e11, "alpha_per_s": 0.31, "converged": true})";

TEST_F(ReportPlate, ThePlateFiguresPlotTheTrace) {
  const Trace tr = plate_trace(true, true);
  const auto out = report(tr, kPlateFit);
  ASSERT_TRUE(specs_.is_object()) << "no FLEXID_SPECS on the page";
  std::vector<std::string> ids;
  for (const auto& [id, spec] : specs_.items()) ids.push_back(id);
  EXPECT_EQ(ids, (std::vector<std::string>{"fig-pixels", "fig-plate-space", "fig-plate-time"}));
  EXPECT_EQ(out.figures, 3);

  // x, y, z over time: a panel each, measured and fitted, then the residuals.
  const json& vc = specs_["fig-plate-time"]["vconcat"];
  ASSERT_EQ(vc.size(), 4u);
  const char* axis[] = {"x", "y", "z"};
  for (int j = 0; j < 3; ++j) {
    const std::string c = axis[j];
    const json& rows = vc[j]["data"]["values"];
    EXPECT_EQ(vc[j]["encoding"]["y"]["title"], c + " [mm]");
    expect_same(column(rows, "measured", "t"), tr.col.at("t_s"), c + " measured t");
    expect_same(column(rows, "measured", "value"), times(tr.col.at(c + "_m"), 1e3), c + " measured");
    expect_same(column(rows, "fitted", "value"), times(tr.col.at(c + "_fit_m"), 1e3), c + " fitted");
    std::vector<double> r;
    for (size_t i = 0; i < tr.col.at("t_s").size(); ++i) r.push_back(1e3 * tr.col.at(c + "_m")[i] - 1e3 * tr.col.at(c + "_fit_m")[i]);
    expect_same(column(vc[3]["data"]["values"], c, "value"), r, c + " residual");
  }

  // The path in space: one row per frame and series with x, y, z; three projections of it.
  const json& rows = specs_["fig-plate-space"]["data"]["values"];
  for (const char* c : {"x", "y", "z"}) {
    expect_same(column(rows, "measured", c), times(tr.col.at(std::string(c) + "_m"), 1e3), std::string(c) + " measured");
    expect_same(column(rows, "fitted", c), times(tr.col.at(std::string(c) + "_fit_m"), 1e3), std::string(c) + " fitted");
  }
  const json& views = specs_["fig-plate-space"]["hconcat"];
  ASSERT_EQ(views.size(), 3u);
  const std::pair<const char*, const char*> hv[] = {{"x", "y"}, {"x", "z"}, {"z", "y"}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(views[k]["encoding"]["x"]["field"], hv[k].first) << k;
    EXPECT_EQ(views[k]["encoding"]["y"]["field"], hv[k].second) << k;
  }

  // Pixels: u and v, measured and fitted, as written (no scaling).
  const json& px = specs_["fig-pixels"]["vconcat"];
  ASSERT_EQ(px.size(), 3u);
  expect_same(column(px[0]["data"]["values"], "measured", "value"), tr.col.at("u_px"), "u measured");
  expect_same(column(px[0]["data"]["values"], "fitted", "value"), tr.col.at("u_fit_px"), "u fitted");
  expect_same(column(px[1]["data"]["values"], "measured", "value"), tr.col.at("v_px"), "v measured");
  expect_same(column(px[1]["data"]["values"], "fitted", "value"), tr.col.at("v_fit_px"), "v fitted");
  EXPECT_EQ(px[0]["encoding"]["y"]["title"], "u [px]");

  // The gnuplot data: t, then measured and fitted x, y, z [mm] (6 significant digits), NaN where z was lost.
  std::ifstream dat(dir_ / "figures" / "fig11_plate_time.dat");
  std::string line;
  for (size_t i = 0; std::getline(dat, line); ++i) {
    std::istringstream ss(line);
    std::vector<std::string> cell((std::istream_iterator<std::string>(ss)), std::istream_iterator<std::string>());
    ASSERT_EQ(cell.size(), 10u) << line;
    EXPECT_NEAR(std::stod(cell[0]), tr.col.at("t_s")[i], 1e-5);
    EXPECT_NEAR(std::stod(cell[1]), 1e3 * tr.col.at("x_m")[i], 1e-5 * 200);
    EXPECT_NEAR(std::stod(cell[6]), 1e3 * tr.col.at("z_fit_m")[i], 1e-5 * 5);
    if (i >= 10 && i < 15)
      EXPECT_EQ(cell[5], "NaN") << i;
    else
      EXPECT_NEAR(std::stod(cell[5]), 1e3 * tr.col.at("z_m")[i], 1e-5 * 5) << i;
  }
  for (const char* f : {"fig10_plate_space.dat", "fig_pixels.dat"}) EXPECT_TRUE(fs::exists(dir_ / "figures" / f)) << f;

  // The PNG copies: each a picture of the canvas the script asks for.
  if (!have("gnuplot")) GTEST_SKIP() << "gnuplot is not installed: the PNG copies are not made";
  const std::map<std::string, cv::Size> pngs = {
      {"fig11_plate_time.png", {1000, 860}}, {"fig10_plate_space.png", {1500, 560}}, {"fig_pixels.png", {1000, 660}}};
  for (const auto& [name, size] : pngs) {
    const cv::Mat img = cv::imread((dir_ / "figures" / name).string());
    ASSERT_FALSE(img.empty()) << name << "\n" << slurp(dir_ / "figures" / "gnuplot.log");
    EXPECT_EQ(img.size(), size) << name;
    EXPECT_NE(std::find(out.pngs.begin(), out.pngs.end(), (dir_ / "figures" / name).string()), out.pngs.end()) << name;
  }
  EXPECT_EQ(slurp(dir_ / "figures" / "gnuplot.log"), "") << "gnuplot warned";
}

// One camera: the trace's z_m is empty; the plate is known from z_fit_m alone (no fit.json). z is
// then the fit's only, and there is no pixel figure without pixel columns.
TEST_F(ReportPlate, OneCameraDrawsTheFittedZOnly) {
  const Trace tr = plate_trace(false, false);
  const auto out = report(tr, "");
  ASSERT_TRUE(specs_.is_object());
  EXPECT_TRUE(specs_.contains("fig-plate-time"));
  EXPECT_TRUE(specs_.contains("fig-plate-space"));
  EXPECT_FALSE(specs_.contains("fig-pixels"));
  EXPECT_FALSE(specs_.contains("fig-path-time"));
  const json& vc = specs_["fig-plate-time"]["vconcat"];
  ASSERT_EQ(vc.size(), 4u);
  EXPECT_TRUE(column(vc[2]["data"]["values"], "measured", "value").empty()) << "no measured z";
  expect_same(column(vc[2]["data"]["values"], "fitted", "value"), times(tr.col.at("z_fit_m"), 1e3), "z fitted");
  EXPECT_TRUE(column(vc[3]["data"]["values"], "z", "value").empty()) << "no z residual";
  EXPECT_EQ(column(vc[3]["data"]["values"], "x", "value").size(), 60u);
  const std::vector<double> zm = column(specs_["fig-plate-space"]["data"]["values"], "measured", "z");
  ASSERT_EQ(zm.size(), 60u);
  for (double z : zm) EXPECT_TRUE(std::isnan(z));
  EXPECT_NE(html_.find("The track has no z (one camera)"), std::string::npos);
  if (have("gnuplot")) {
    EXPECT_FALSE(cv::imread((dir_ / "figures" / "fig11_plate_time.png").string()).empty());
    EXPECT_FALSE(cv::imread((dir_ / "figures" / "fig10_plate_space.png").string()).empty());
    EXPECT_EQ(slurp(dir_ / "figures" / "gnuplot.log"), "") << "gnuplot warned";
  }
}

// A beam's trace (no z columns) with pixel columns: the beam's figures and the pixel figure.
TEST_F(ReportPlate, ABeamTraceKeepsTheBeamFigures) {
  Trace tr = plate_trace(true, true);
  tr.names = {"t_s", "x_m", "y_m", "x_fit_m", "y_fit_m", "u_px", "v_px", "u_fit_px", "v_fit_px"};
  report(tr, R"({"model": "beam", "dimensions": 2, "youngs_modulus_pa": 2.0e11})");
  ASSERT_TRUE(specs_.is_object());
  std::vector<std::string> ids;
  for (const auto& [id, spec] : specs_.items()) ids.push_back(id);
  EXPECT_EQ(ids, (std::vector<std::string>{"fig-path-plane", "fig-path-time", "fig-pixels"}));
  const json& rows = specs_["fig-path-time"]["vconcat"][0]["data"]["values"];
  expect_same(column(rows, "y measured", "mm"), times(tr.col.at("y_m"), 1e3), "y measured");
  expect_same(column(rows, "y fitted", "mm"), times(tr.col.at("y_fit_m"), 1e3), "y fitted");
  expect_same(column(specs_["fig-pixels"]["vconcat"][1]["data"]["values"], "fitted", "value"), tr.col.at("v_fit_px"),
              "v fitted");
}

// The plate's figures render in a real browser without a script error, each with plotted data.
TEST_F(ReportPlate, ChromiumRendersThePlateFigures) {
  if (std::getenv("FLEXID_SANITIZED")) GTEST_SKIP() << "Chromium is too slow beside the sanitizers; Release runs it";
  if (flexid::app::report::chart_library().script.empty())
    GTEST_SKIP() << "this build has no charting library: " << flexid::app::report::chart_library().problem;
  ASSERT_TRUE(have("chromium")) << "headless Chromium is needed (scripts/setup.sh installs Debian's chromium)";
  report(plate_trace(true, true), kPlateFit);
  const std::string cmd = "timeout 90 chromium --headless --no-sandbox --disable-gpu --no-first-run "
                          "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
                          (dir_ / "profile").string() + " --virtual-time-budget=20000 --window-size=1100,3000 --dump-dom 'file://" +
                          (dir_ / "report.html").string() + "' > " + (dir_ / "dom.html").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string dom = slurp(dir_ / "dom.html");
  EXPECT_NE(dom.find("data-plots-expected=\"3\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-plots-rendered=\"3\""), std::string::npos);
  EXPECT_NE(dom.find("data-script-errors=\"0\""), std::string::npos);
  const size_t at = dom.find("<pre id=\"script-errors\">");
  ASSERT_NE(at, std::string::npos);
  const std::string empty_errors = "<pre id=\"script-errors\"></pre>";
  EXPECT_EQ(dom.substr(at, empty_errors.size()), empty_errors) << dom.substr(at, 400);
  // Each figure drew its lines: SVG paths in its element.
  for (const char* id : {"fig-plate-time", "fig-plate-space", "fig-pixels"}) {
    const size_t from = dom.find(std::string("id=\"") + id + "\"");
    ASSERT_NE(from, std::string::npos) << id;
    const size_t to = dom.find("class=\"caption\"", from);
    EXPECT_NE(dom.substr(from, to - from).find("mark-line"), std::string::npos) << id << ": no line drawn";
  }
}

}  // namespace
