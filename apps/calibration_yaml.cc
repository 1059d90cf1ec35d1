#include "calibration_yaml.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "input_error.h"
#include "yaml_section.h"

namespace flexid::app {

tracker::CameraCalibration read_calibration(const std::string& file) {
  const YamlSection top(file, load_yaml_file(file), "",
                        {"origin_px", "metres_per_px", "x_axis_deg", "camera_matrix", "dist_coeffs", "image_size_px",
                         "reprojection_rms_px", "square_m"});
  tracker::CameraCalibration c;
  const Eigen::VectorXd o = top.numbers("origin_px", 2);
  c.planar.origin_px = {o[0], o[1]};
  c.planar.metres_per_px = top.number("metres_per_px");
  c.planar.x_axis_deg = top.number("x_axis_deg");
  try {
    c.planar.validate();
  } catch (const std::invalid_argument& e) {
    top.fail("metres_per_px", e.what());
  }
  if (top.has("image_size_px")) top.numbers("image_size_px", 2);
  if (top.has("reprojection_rms_px")) top.number("reprojection_rms_px");
  if (top.has("square_m")) top.number("square_m");
  if (top.has("camera_matrix") != top.has("dist_coeffs"))
    top.fail(top.has("camera_matrix") ? "camera_matrix" : "dist_coeffs", "camera_matrix and dist_coeffs must be given together");
  if (top.has("camera_matrix")) {
    tracker::LensModel lens;
    const YAML::Node m = top.node()["camera_matrix"];
    const std::string bad = "'camera_matrix' must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]] (three lists of three numbers)";
    if (!m.IsSequence() || m.size() != 3) top.fail("camera_matrix", bad);
    for (int i = 0; i < 3; ++i) {
      if (!m[i].IsSequence() || m[i].size() != 3) top.fail("camera_matrix", bad);
      for (int j = 0; j < 3; ++j) {
        double x = 0;
        if (!m[i][j].IsScalar() || !YAML::convert<double>::decode(m[i][j], x) || !std::isfinite(x)) top.fail("camera_matrix", bad);
        lens.camera_matrix(i, j) = x;
      }
    }
    const YAML::Node d = top.node()["dist_coeffs"];
    if (!d.IsSequence()) top.fail("dist_coeffs", "'dist_coeffs' must be a list of numbers (k1, k2, p1, p2[, k3 ...])");
    const Eigen::VectorXd dv = top.numbers("dist_coeffs", static_cast<int>(d.size()));
    lens.dist_coeffs.assign(dv.data(), dv.data() + dv.size());
    try {
      lens.validate();
    } catch (const std::invalid_argument& e) {
      top.fail(std::string(e.what()).rfind("dist_coeffs", 0) == 0 ? "dist_coeffs" : "camera_matrix", e.what());
    }
    c.lens = lens;
  }
  return c;
}

std::string calibration_yaml(const tracker::CameraCalibration& c, const std::string& comment, const std::string& extra) {
  std::ostringstream o;
  char b[256];
  if (!comment.empty()) o << "# " << comment << "\n";
  std::snprintf(b, sizeof b, "origin_px: [%.6f, %.6f]\nmetres_per_px: %.10e\nx_axis_deg: %.8f\n", c.planar.origin_px.x,
                c.planar.origin_px.y, c.planar.metres_per_px, c.planar.x_axis_deg);
  o << b;
  if (c.lens) {
    const auto& k = c.lens->camera_matrix;
    o << "camera_matrix: [";
    for (int i = 0; i < 3; ++i) {
      std::snprintf(b, sizeof b, "%s[%.10g, %.10g, %.10g]", i ? ", " : "", k(i, 0), k(i, 1), k(i, 2));
      o << b;
    }
    o << "]\ndist_coeffs: [";
    for (size_t i = 0; i < c.lens->dist_coeffs.size(); ++i) {
      std::snprintf(b, sizeof b, "%s%.10g", i ? ", " : "", c.lens->dist_coeffs[i]);
      o << b;
    }
    o << "]\n";
  }
  o << extra;
  return o.str();
}

}  // namespace flexid::app
