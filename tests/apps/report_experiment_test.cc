// The report's experiment section, read back from the page: the structure (a hand-made beam and the
// bundled plate), the footage and the frame rate used and why, the calibration (planar and
// perspective), the version and the commands. Expected numbers are the input files'.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using flexid::testing::slurp;

// The section's value for `label` (the second cell of its row); empty when there is no such row.
std::string value_of(const std::string& html, const std::string& label) {
  const size_t at = html.find("<tr><td>" + label + "</td><td>");
  if (at == std::string::npos) return "";
  const size_t a = at + 8 + label.size() + 9;
  return html.substr(a, html.find("</td></tr>", a) - a);
}

// The numbers in a text, in order (HTML entities such as &sup3; left out).
std::vector<double> numbers(const std::string& html) {
  const std::string text = std::regex_replace(html, std::regex("&[a-z0-9]+;"), " ");
  std::vector<double> v;
  const std::regex re(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod(it->str()));
  return v;
}

void expect_numbers(const std::string& html, const std::string& label, const std::vector<double>& want) {
  const std::vector<double> got = numbers(value_of(html, label));
  ASSERT_EQ(got.size(), want.size()) << label << ": '" << value_of(html, label) << "'";
  // The page prints 6 significant digits.
  for (size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(got[i], want[i], 5e-6 * std::abs(want[i]) + 1e-15) << label << " #" << i;
}

class ReportExperiment : public flexid::testing::CliTest {
 protected:
  ReportExperiment() : CliTest("flexid_report_experiment") {}
  void SetUp() override {
    CliTest::SetUp();
    std::ofstream(p("exp.yaml")) << R"(beam:
  length_m: 0.400
  cross_section: {shape: rectangle, width_m: 0.02, thickness_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  elements: 6
tip_body: {mass_kg: 0.005, com_offset_m: [0.01, 0.002], inertia_kg_m2: 3.0e-7}
marker_offset_m: [0.004, 0.0]
gravity_m_s2: 9.81
damping: {alpha_per_s: 0.6, beta_s: 2.0e-5}
initial: {shape: static_tip_force, tip_force_n: [0.0, 0.005]}
simulation: {duration_s: 1.5, step_s: 5.0e-4}
)";
    std::ofstream(p("cal.yaml")) << "origin_px: [20.0, 60.0]\nmetres_per_px: 2.5e-3\nx_axis_deg: 1.5\n";
    std::ofstream(p("track.csv")) << "frame,t_s,u_px,v_px,x_m,y_m,quality\n0,0,20,60,0,0,1\n1,0.002,21,60,0.0025,0,1\n";
  }
  // `flexid report` of the one-row track with the experiment and `extra`; the page.
  std::string report(const std::string& extra) {
    const flexid::testing::Outcome o = run("report --track " + p("track.csv") + " --out " + p("out") + " " + extra);
    EXPECT_EQ(o.code, 0) << o.err;
    return slurp(dir_ / "out" / "report.html");
  }
};

TEST_F(ReportExperiment, TheBeamIsStatedWithItsNumbers) {
  const std::string html = report("--experiment " + p("exp.yaml") + " --calibration " + p("cal.yaml"));
  EXPECT_EQ(value_of(html, "structure"), "beam (ANCF cantilever)");
  expect_numbers(html, "length", {0.4});
  expect_numbers(html, "cross section", {0.02, 0.001});
  EXPECT_NE(value_of(html, "cross section").find("rectangle"), std::string::npos);
  expect_numbers(html, "elements", {6});
  expect_numbers(html, "density", {7850});
  expect_numbers(html, "E (start value)", {2.0e11});
  expect_numbers(html, "tip body", {0.005, 0.01, 0.002, 3.0e-7});
  expect_numbers(html, "marker offset (t, n)", {0.004, 0});
  expect_numbers(html, "gravity", {0, -9.81});
  expect_numbers(html, "damping (start values)", {0.6, 1, 2.0e-5});
  expect_numbers(html, "initial condition", {0, 0.005, 0});
  EXPECT_NE(value_of(html, "initial condition").find("static under the tip force"), std::string::npos);
  expect_numbers(html, "simulation", {1.5, 5.0e-4});
  // The planar calibration.
  EXPECT_EQ(value_of(html, "form"), "planar");
  expect_numbers(html, "origin", {20, 60});
  expect_numbers(html, "scale", {2.5e-3, 2.5});
  expect_numbers(html, "x axis angle", {1.5});
  EXPECT_EQ(value_of(html, "footage"), "not given");
}

TEST_F(ReportExperiment, ThePlateAndAPerspectiveCameraAreStated) {
  std::ofstream(p("persp.yaml")) << R"(cameras:
  - name: side
    image_size_px: [200, 120]
    camera_matrix: [[800.0, 0.0, 100.0], [0.0, 810.0, 60.0], [0.0, 0.0, 1.0]]
    dist_coeffs: []
    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    translation_m: [0.1, -0.2, 1.5]
)";
  const std::string plate = (fs::path(FLEXID_SOURCE_DIR) / "videos" / "plate" / "experiment.yaml").string();
  const std::string html = report("--experiment " + plate + " --calibration " + p("persp.yaml"));
  EXPECT_EQ(value_of(html, "structure"), "plate (ANCF)");
  expect_numbers(html, "length, width, thickness", {0.4, 0.204, 0.0004});
  expect_numbers(html, "elements", {4, 2});
  // Isotropic E = 1.9e11, nu = 0.3: E12 = E / (2 (1 + nu)).
  expect_numbers(html, "E11 (start value), E22, E12", {1.9e11, 1.9e11, 1.9e11 / 2.6});
  expect_numbers(html, "&nu;12", {0.3});
  expect_numbers(html, "tip body", {0.4, 0, 0, 0, 0, 0, 0, 0});
  expect_numbers(html, "marker", {0.102, 0, 0, 0});
  expect_numbers(html, "initial condition", {0, -0.5, 0.05, 0});
  expect_numbers(html, "simulation", {5, 1e-3});
  EXPECT_EQ(value_of(html, "form"), "perspective, 1 camera(s)");
  expect_numbers(html, "camera 1 (side): focal length (fx, fy)", {800, 810});
  expect_numbers(html, "camera 1 (side): image size", {200, 120});
  // The camera centre -R^T t with R = I.
  expect_numbers(html, "camera 1 (side): position", {-0.1, 0.2, -1.5});
}

TEST_F(ReportExperiment, TheFootageRateVersionAndCommandsAreStated) {
  const std::string video = p("clip.avi");
  const flexid::testing::Outcome s = run("synth " + p("exp.yaml") + " --calibration " + p("cal.yaml") + " -o " + video +
                                         " --truth " + p("truth.csv") + " --fps 30 --width 200 --height 120 --duration-s 0.2 -q");
  ASSERT_EQ(s.code, 0) << s.err;
  const int frames = flexid::testing::lines(slurp(p("truth.csv"))) - 1;  // header + one row per frame
  const std::string args = "--experiment " + p("exp.yaml") + " --calibration " + p("cal.yaml") + " --video " + video;
  std::string html = report(args + " --fps 500");
  EXPECT_EQ(value_of(html, "frame rate used"), "500 frames/s: --fps 500 (the file says 30)");
  EXPECT_EQ(value_of(html, "image size"), "200 x 120 px");
  expect_numbers(html, "frames (the file's header)", {static_cast<double>(frames)});
  expect_numbers(html, "frames tracked", {2});
  EXPECT_EQ(value_of(html, "file"), "<code>" + video + "</code>");
  // flexid's version: the top CMakeLists.txt's project(flexid VERSION ...).
  std::smatch m;
  const std::string cmake = slurp(fs::path(FLEXID_SOURCE_DIR) / "CMakeLists.txt");
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(flexid VERSION ([0-9.]+))")));
  EXPECT_EQ(value_of(html, "flexid version"), m[1].str());
  EXPECT_EQ(value_of(html, "made by").rfind("<code>flexid report --track " + p("track.csv"), 0), 0u)
      << value_of(html, "made by");
  EXPECT_EQ(value_of(html, "how to reproduce"), "<code>flexid run " + video + " --experiment " + p("exp.yaml") +
                                                    " --calibration " + p("cal.yaml") + " --fps 500 --out " + p("out") +
                                                    "</code>");

  html = report(args);
  EXPECT_EQ(value_of(html, "frame rate used"), "30 frames/s: the file's header (container)");
  html = report("");
  EXPECT_EQ(value_of(html, "how to reproduce"),
            "not enough known: the footage, the experiment and the calibration are needed");
  EXPECT_EQ(value_of(html, "experiment"), "not given");
}

}  // namespace
