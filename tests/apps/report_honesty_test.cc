// The report says what the stage files say, next to what it concerns: hand-made identify.json and
// fit.json (a harmonic at 2 f1, an untrusted fit, amplitude-dependent damping, old plain-string
// warnings), an uncalibrated track in pixels, stages not run, and the experiment section's numbers
// read back from the page. Every expected value is the hand-made input's, not the report's code.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli_fixture.h"
#include "report/report.h"

namespace {

namespace fs = std::filesystem;
using flexid::testing::slurp;
using nlohmann::json;
namespace report = flexid::app::report;

// A damped oscillation of the marker at f1 = 2.5 Hz with a 2 f1 harmonic, 4 s at 100 frames/s; in
// metres (x_m, y_m) or, uncalibrated, in pixels only (x_m, y_m empty).
void write_track(const fs::path& file, bool calibrated) {
  std::ofstream tr(file);
  tr << "frame,t_s,u_px,v_px,x_m,y_m,quality\n";
  for (int k = 0; k < 400; ++k) {
    const double t = k / 100.0;
    const double y = -0.02 * std::exp(-0.3 * t) * std::cos(2 * M_PI * 2.5 * t) + 0.002 * std::cos(2 * M_PI * 5.0 * t);
    char line[200];
    if (calibrated)
      std::snprintf(line, sizeof line, "%d,%.4f,%.4f,%.4f,%.6e,%.6e,0.95\n", k, t, 180.0, 30 - y / 2.5e-3, 0.4, y);
    else
      std::snprintf(line, sizeof line, "%d,%.4f,%.4f,%.4f,,,0.95\n", k, t, 180.0, 30 - y / 2.5e-3);
    tr << line;
  }
}

// The first mode with sliding windows (amplitudes 20, 15, 10 mm), the harmonic at 2 f1, a second
// true mode at 15.67 Hz; Rayleigh from f1 and the harmonic.
json identify_json(const std::string& signal) {
  return json::parse(R"({"signal": "y_m", "samples": 400,
 "modes": [{"f_hz": 2.5003, "f_std_hz": 0.0021, "zeta": 0.019098, "zeta_std": 0.0007, "decay_rate_per_s": 0.3,
            "possible_harmonic": false,
            "peak_decrement": {"amplitude_bands": [{"amplitude_min": 0.004, "amplitude_max": 0.008, "zeta": 0.5}],
                               "sliding_windows": {"cycles_per_window": 4, "t_s": [0.8, 1.6, 2.4],
                                                   "amplitude": [0.020, 0.015, 0.010], "zeta": [0.020, 0.018, 0.015],
                                                   "zeta_std": [0.001, 0.0015, 0.002],
                                                   "log_decrement": [0.126, 0.113, 0.094],
                                                   "log_decrement_std": [0.006, 0.009, 0.012]}}},
           {"f_hz": 5.0011, "f_std_hz": 0.004, "zeta": 0.0123, "possible_harmonic": true, "harmonic_of": 1,
            "harmonic_order": 2},
           {"f_hz": 15.67, "zeta": 0.0041, "possible_harmonic": false}],
 "youngs_modulus_pa": 1.9876e11, "youngs_modulus_std_pa": 2.0e9,
 "rayleigh": {"alpha_per_s": 0.5432, "beta_s": 3.1e-5, "f_hz": [2.5003, 5.0011]},
 "warnings": [{"code": "harmonic", "severity": "warning", "text": "the peak at 5.001 Hz is 2 x f1, a harmonic",
               "concerns": "modes[1]"},
              {"code": "amplitude_dependent_damping", "severity": "warning",
               "text": "zeta1 falls from 0.020 to 0.015 as the amplitude decays", "concerns": "modes[0]"},
              {"code": "short_record", "severity": "untrusted", "text": "only 4 s of record", "concerns": ""}]})")
      .patch(json::array({{{"op", "replace"}, {"path", "/signal"}, {"value", signal}}}));
}

const char* const kUntrustedFit = R"({"youngs_modulus_pa": 2.0034e11, "youngs_modulus_std_pa": 1.0e8,
 "alpha_per_s": 0.6071, "alpha_std_per_s": 0.0012, "time_shift_s": 0.001, "rms_residual_m": 1.2e-4,
 "trusted": false, "untrusted_reason": "the fit stopped at its iteration limit",
 "warnings": [{"code": "amplitude_dependent_damping", "severity": "untrusted",
               "text": "alpha stands for a damping that changes with amplitude", "concerns": "alpha_per_s"},
              {"code": "time_shift", "severity": "warning", "text": "the time shift is at its bound",
               "concerns": "time_shift_s"}]})";

// The page's figure specifications (the script's FLEXID_SPECS object).
json specs_of(const std::string& html) {
  const std::string start = "const FLEXID_SPECS = ";
  const size_t a = html.find(start);
  const size_t b = html.find(";\nconst FLEXID_PNG_FALLBACK", a);
  if (a == std::string::npos || b == std::string::npos) return json();
  return json::parse(html.substr(a + start.size(), b - a - start.size()));
}

// The table row whose first cell is `label` (the whole <tr>...</tr>); empty when there is none.
std::string row_of(const std::string& html, const std::string& label) {
  const size_t at = html.find("<td>" + label + "</td>");
  if (at == std::string::npos) return "";
  const size_t begin = html.rfind("<tr", at), end = html.find("</tr>", at);
  return html.substr(begin, end - begin);
}

class ReportHonesty : public flexid::testing::CliTest {
 protected:
  ReportHonesty() : CliTest("flexid_report_honesty") {}
  // write_report on the files made here; returns the page.
  std::string page(report::ReportInput in) {
    in.out_dir = p("out");
    const report::ReportOutput o = report::write_report(in);
    return slurp(o.html);
  }
  report::ReportInput files(bool calibrated, const std::string& signal, const char* fit) {
    write_track(dir_ / "track.csv", calibrated);
    std::ofstream(dir_ / "identify.json") << identify_json(signal).dump(1);
    report::ReportInput in;
    in.track_csv = p("track.csv");
    in.identify_json = p("identify.json");
    if (fit) {
      std::ofstream(dir_ / "fit.json") << fit;
      in.fit_json = p("fit.json");
    }
    return in;
  }
};

TEST_F(ReportHonesty, AHarmonicIsLabelledAsOneAndSkippedInTheNumbering) {
  report::ReportInput in = files(true, "y_m", nullptr);
  in.truth = {{"f2_hz", 15.6}};
  const std::string html = page(in);
  const std::string harmonic = row_of(html, "2 &times; f<sub>1</sub> (harmonic)");
  ASSERT_FALSE(harmonic.empty()) << "the 5 Hz peak is labelled as a harmonic";
  EXPECT_NE(harmonic.find("5.0011 &plusmn; 0.004"), std::string::npos) << harmonic;
  EXPECT_NE(harmonic.find("class=\"wnote warning\" data-concerns=\"modes[1]\""), std::string::npos) << harmonic;
  EXPECT_NE(harmonic.find("the peak at 5.001 Hz is 2 x f1, a harmonic"), std::string::npos) << harmonic;
  // The next true mode is f2 (15.67 Hz, compared with the true f2 = 15.6: +0.449 %); there is no f3.
  const std::string f2 = row_of(html, "f<sub>2</sub>");
  EXPECT_NE(f2.find("15.67"), std::string::npos) << f2;
  EXPECT_NE(f2.find("+0.449 %"), std::string::npos) << f2;
  EXPECT_EQ(html.find("f<sub>3</sub>"), std::string::npos);
  EXPECT_NE(row_of(html, "&zeta; of 2 &times; f<sub>1</sub> (harmonic)").find("0.0123"), std::string::npos);
  EXPECT_NE(row_of(html, "&zeta;<sub>2</sub>").find("0.0041"), std::string::npos);
  // The Rayleigh rows say they came from the harmonic.
  for (const char* r : {"&alpha; (Rayleigh, mass)", "&beta; (Rayleigh, stiffness)"})
    EXPECT_NE(row_of(html, r).find("from the 2 x f1 (harmonic) peak at 5.0011 Hz"), std::string::npos) << r;
  // The spectrum labels the peak as a harmonic (its own colour) and carries the warning.
  const json spec = specs_of(html)["fig-spectrum"];
  std::vector<std::string> labels, kinds;
  for (const json& m : spec["layer"][1]["data"]["values"]) {
    labels.push_back(m["label"]);
    kinds.push_back(m["kind"]);
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"f1 = 2.5003 Hz", "2 x f1 (harmonic) = 5.0011 Hz", "f2 = 15.67 Hz"}));
  EXPECT_EQ(kinds, (std::vector<std::string>{"mode", "harmonic", "mode"}));
  const size_t box = html.find("id=\"box-fig-spectrum\"");
  const std::string spectrum_box = html.substr(box, html.find("</div>\n", html.find("caption", box)) - box);
  EXPECT_NE(spectrum_box.find("the peak at 5.001 Hz is 2 x f1, a harmonic"), std::string::npos) << spectrum_box;
}

TEST_F(ReportHonesty, AnUntrustedFitShowsItsReasonBesideEAndAlpha) {
  const std::string html = page(files(true, "y_m", kUntrustedFit));
  const std::string reason = "fit: the fit stopped at its iteration limit";
  for (const char* r : {"E (Young's modulus)", "&alpha; (Rayleigh, mass)"}) {
    const std::string row = row_of(html, r);
    EXPECT_NE(row.find("<span class=\"wnote untrusted\" data-concerns=\"\" data-code=\"untrusted\">untrusted, " + reason),
              std::string::npos) << row;
    EXPECT_NE(row.find("<td class=\"untrusted\">"), std::string::npos) << "the fit's value is marked: " << row;
  }
  EXPECT_EQ(row_of(html, "&beta; (Rayleigh, stiffness)").find(reason), std::string::npos);
  EXPECT_NE(row_of(html, "&alpha; (Rayleigh, mass)").find("untrusted, fit: alpha stands for a damping"),
            std::string::npos);
  EXPECT_NE(row_of(html, "time shift").find("class=\"wnote warning\" data-concerns=\"time_shift_s\""), std::string::npos);
  // The stage is amber "untrusted" with the reason; the whole-result warning is above the table.
  EXPECT_NE(html.find("<tr class=\"untrusted\" data-stage=\"fit\"><td>fit</td><td class=\"state\">untrusted</td><td>"
                      "</td><td>the fit stopped at its iteration limit</td>"),
            std::string::npos);
  const size_t table = html.find("<table class=\"params\"");
  const size_t whole = html.find("untrusted, identify: only 4 s of record");
  ASSERT_NE(whole, std::string::npos);
  EXPECT_LT(whole, table);
  EXPECT_GT(whole, html.find("<div class=\"result-notes\">"));
  // "untrusted" is drawn stronger than "warning".
  EXPECT_NE(html.find(".wnote.warning{background:#fff6d6"), std::string::npos);
  EXPECT_NE(html.find(".wnote.untrusted{background:#fde2e2;border-color:#c00000;color:#8b0000;font-weight:bold}"),
            std::string::npos);
}

TEST_F(ReportHonesty, AmplitudeDependentDampingHasItsFigureAndNotes) {
  const std::string html = page(files(true, "y_m", kUntrustedFit));
  const std::string zeta1 = row_of(html, "&zeta;<sub>1</sub>");
  EXPECT_NE(zeta1.find("zeta1 falls from 0.020 to 0.015"), std::string::npos) << zeta1;
  EXPECT_EQ(row_of(html, "f<sub>1</sub>").find("zeta1 falls"), std::string::npos);
  const json spec = specs_of(html)["fig-damping-amplitude"];
  ASSERT_TRUE(spec.is_object());
  const json& rows = spec["data"]["values"];
  ASSERT_EQ(rows.size(), 3u);
  const double amp[] = {20, 15, 10}, zeta[] = {0.020, 0.018, 0.015}, sd[] = {0.001, 0.0015, 0.002};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(rows[i]["amplitude"].get<double>(), amp[i], 1e-12) << i;
    EXPECT_DOUBLE_EQ(rows[i]["zeta"].get<double>(), zeta[i]);
    EXPECT_NEAR(rows[i]["zeta_lo"].get<double>(), zeta[i] - sd[i], 1e-15);
    EXPECT_NEAR(rows[i]["zeta_hi"].get<double>(), zeta[i] + sd[i], 1e-15);
  }
  EXPECT_EQ(spec["layer"][1]["encoding"]["x"]["title"], "amplitude [mm]");
  // Both warnings of that code (identify's about mode 1, the fit's about alpha) in the captions of
  // the damping and the decay figures.
  for (const char* fig : {"box-fig-damping-amplitude", "box-fig-decay"}) {
    const size_t box = html.find(fig);
    ASSERT_NE(box, std::string::npos) << fig;
    const std::string part = html.substr(box, html.find("PNG:", box) - box);
    EXPECT_NE(part.find("zeta1 falls from 0.020 to 0.015"), std::string::npos) << fig;
    EXPECT_NE(part.find("alpha stands for a damping that changes with amplitude"), std::string::npos) << fig;
  }
  EXPECT_NE(html.find("sliding windows of 4 cycles"), std::string::npos);
  // Without sliding windows: the amplitude bands, at the band's middle (6 mm).
  json id = identify_json("y_m");
  id["modes"][0]["peak_decrement"].erase("sliding_windows");
  std::ofstream(dir_ / "identify.json") << id.dump();
  report::ReportInput in;
  in.track_csv = p("track.csv");
  in.identify_json = p("identify.json");
  const json bands = specs_of(page(in))["fig-damping-amplitude"]["data"]["values"];
  ASSERT_EQ(bands.size(), 1u);
  EXPECT_NEAR(bands[0]["amplitude"].get<double>(), 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(bands[0]["zeta"].get<double>(), 0.5);
}

TEST_F(ReportHonesty, PlainStringWarningsStillReachThePage) {
  report::ReportInput in = files(true, "y_m", R"({"youngs_modulus_pa": 2e11, "warning": "E hit its bound"})");
  json id = identify_json("y_m");
  id["warnings"] = {"one mode only: no Rayleigh beta"};
  std::ofstream(dir_ / "identify.json") << id.dump();
  const std::string html = page(in);
  const size_t table = html.find("<table class=\"params\"");
  for (const char* w : {"<span class=\"wnote warning\" data-concerns=\"\">identify: one mode only: no Rayleigh beta",
                        "<span class=\"wnote warning\" data-concerns=\"\">fit: E hit its bound"}) {
    const size_t at = html.find(w);
    ASSERT_NE(at, std::string::npos) << w;
    EXPECT_LT(at, table) << w;
  }
}

// identify's possible_harmonic alone (no harmonic_order) keeps the mode's number and says so beside it.
TEST_F(ReportHonesty, APossibleHarmonicKeepsItsNumberWithANote) {
  report::ReportInput in = files(true, "y_m", nullptr);
  json id = identify_json("y_m");
  id["modes"][1] = {{"f_hz", 7.52}, {"zeta", 0.01}, {"possible_harmonic", true}};
  id["warnings"] = json::array();
  std::ofstream(dir_ / "identify.json") << id.dump();
  const std::string html = page(in);
  const std::string f2 = row_of(html, "f<sub>2</sub>");
  EXPECT_NE(f2.find("7.52"), std::string::npos) << f2;
  EXPECT_NE(f2.find("possibly a harmonic: 3.008 x f1"), std::string::npos) << f2;
  EXPECT_NE(row_of(html, "f<sub>3</sub>").find("15.67"), std::string::npos);
  EXPECT_EQ(html.find("(harmonic)</td>"), std::string::npos);
}

TEST_F(ReportHonesty, AnUncalibratedTrackIsShownInPixels) {
  const std::string html = page(files(false, "v_px", nullptr));
  const json specs = specs_of(html);
  EXPECT_EQ(specs["fig-spectrum"]["layer"][0]["encoding"]["y"]["title"], "amplitude [px]");
  EXPECT_EQ(specs["fig-decay"]["layer"][0]["encoding"]["y"]["title"], "v_px - mean [px]");
  EXPECT_EQ(specs["fig-damping-amplitude"]["layer"][1]["encoding"]["x"]["title"], "amplitude [px]");
  // Pixels are not scaled: the windows' amplitudes as written (0.02 px ...), the decay's first sample
  // v - mean in px (v = 30 - y / 2.5e-3).
  EXPECT_NEAR(specs["fig-damping-amplitude"]["data"]["values"][0]["amplitude"].get<double>(), 0.020, 1e-15);
  const std::vector<std::vector<std::string>> track = flexid::testing::read_csv(p("track.csv"));
  double mean = 0;
  for (size_t i = 1; i < track.size(); ++i) mean += std::stod(track[i][3]);
  mean /= static_cast<double>(track.size() - 1);
  EXPECT_NEAR(specs["fig-decay"]["layer"][0]["data"]["values"][0]["v"].get<double>(), std::stod(track[1][3]) - mean, 1e-9);
  EXPECT_EQ(specs["fig-pixels"]["vconcat"][0]["encoding"]["y"]["title"], "u [px]");
  for (const char* fig : {"fig-spectrum", "fig-decay", "fig-damping-amplitude", "fig-pixels"})
    EXPECT_EQ(specs[fig].dump().find("[mm]"), std::string::npos) << fig;
  // Without identify.json the report picks the track's v_px, still in px.
  report::ReportInput alone;
  alone.track_csv = p("track.csv");
  EXPECT_EQ(specs_of(page(alone))["fig-spectrum"]["layer"][0]["encoding"]["y"]["title"], "amplitude [px]");
}

TEST_F(ReportHonesty, AStageNotAskedForIsNotRun) {
  write_track(dir_ / "track.csv", true);
  const flexid::testing::Outcome o = run("report --track " + p("track.csv") + " --out " + p("out"));
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string html = slurp(dir_ / "out" / "report.html");
  EXPECT_NE(html.find("<tr class=\"ok\" data-stage=\"track\"><td>track</td><td class=\"state\">ok</td>"), std::string::npos);
  for (const char* s : {"identify", "fit"})
    EXPECT_NE(html.find(std::string("<tr class=\"notrun\" data-stage=\"") + s + "\"><td>" + s +
                        "</td><td class=\"state\">not run</td><td></td><td>no " + s + ".json given</td>"),
              std::string::npos)
        << s;
  EXPECT_EQ(html.find("<tr class=\"failed\""), std::string::npos);
  EXPECT_EQ(html.find(">failed<"), std::string::npos);
  EXPECT_EQ(html.find("cannot be opened"), std::string::npos);
  EXPECT_NE(html.find("tr.notrun td{color:#888}"), std::string::npos) << "not run is grey";
  EXPECT_EQ(run("report --track " + p("track.csv")).code, 2) << "no DIR and no --out: nowhere to write";
}

}  // namespace

namespace {
// A fit with a hand-made budget: 1.5 GPa of 2.0 from the diameter's default tolerance.
const char* const kBudgetFit = R"({"youngs_modulus_pa": 2.0e11, "youngs_modulus_std_pa": 2.0e9,
 "alpha_per_s": 0.02, "alpha_std_per_s": 0.001, "time_shift_s": 0.0, "rms_residual_m": 1e-4, "trusted": true,
 "uncertainty": {
   "youngs_modulus_pa": {"total": 2.0e9, "white_noise_std": 3.0e6, "components": [
     {"name": "statistical", "kind": "A", "std": 4.0e8, "share": 0.04, "description": "the residuals' scatter"},
     {"name": "diameter_m", "kind": "B", "std": 1.5e9, "share": 0.5625, "input_value": 1e-3, "input_std": 2e-6,
      "input_unit": "m", "default": true, "default_rule": "0.2 % of the value", "description": "d"}]},
   "alpha_per_s": {"total": 0.001, "white_noise_std": 1e-5, "components": [
     {"name": "statistical", "kind": "A", "std": 0.0008, "share": 0.64, "description": "the residuals' scatter"},
     {"name": "diameter_m", "kind": "B", "std": 0.0006, "share": 0.36, "input_value": 1e-3, "input_std": 2e-6,
      "input_unit": "m", "default": true, "default_rule": "0.2 % of the value", "description": "d"}]}},
 "uncertainty_method": {"not_included": ["the camera's intrinsics and pose"]}})";
}  // namespace

TEST_F(ReportHonesty, TheUncertaintyBudgetIsATableOfItsComponents) {
  const std::string html = page(files(true, "y_m", kBudgetFit));
  ASSERT_NE(html.find("<table class=\"budget\">"), std::string::npos);
  const std::string d = row_of(html, "diameter_m");
  // E 1.5 GPa, 56.25 % of the variance; alpha 0.0006 1/s, 36 %; the tolerance and that it is the default.
  EXPECT_NE(d.find("<td>1.5</td><td>56 %</td><td>0.0006</td><td>36 %</td>"), std::string::npos) << d;
  EXPECT_NE(d.find("2e-06 m (default: 0.2 % of the value)"), std::string::npos) << d;
  EXPECT_NE(row_of(html, "statistical").find("<td>0.4</td><td>4 %</td>"), std::string::npos);
  const std::string total = row_of(html, "total (root-sum-square)");
  EXPECT_NE(total.find("<td>2</td><td>100 %</td><td>0.001</td>"), std::string::npos) << total;
  EXPECT_NE(total.find("white-noise standard error alone: E 0.003 GPa"), std::string::npos) << total;
  EXPECT_NE(html.find("Not in the budget: the camera's intrinsics and pose;"), std::string::npos);
  // Without a budget (an earlier fit.json) there is no table.
  EXPECT_EQ(page(files(true, "y_m", kUntrustedFit)).find("<table class=\"budget\">"), std::string::npos);
}
