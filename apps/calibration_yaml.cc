#include "calibration_yaml.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "input_error.h"
#include "yaml_section.h"

namespace flexid::app {

namespace {

const std::vector<std::string> kPlanarKeys{"origin_px", "metres_per_px", "x_axis_deg", "camera_matrix", "dist_coeffs", "image_size_px"};
const std::vector<std::string> kCameraKeys{"name", "image_size_px", "camera_matrix", "dist_coeffs", "rotation", "translation_m"};

// A 3 x 3 matrix written as three lists of three numbers.
cv::Matx33d matrix3(const YamlSection& s, const std::string& key, const std::string& bad) {
  const YAML::Node m = s.node()[key];
  if (!m) s.numbers(key, 3);  // the "missing key" error
  cv::Matx33d out;
  if (!m.IsSequence() || m.size() != 3) s.fail(key, bad);
  for (int i = 0; i < 3; ++i) {
    if (!m[i].IsSequence() || m[i].size() != 3) s.fail(key, bad);
    for (int j = 0; j < 3; ++j) {
      double x = 0;
      if (!m[i][j].IsScalar() || !YAML::convert<double>::decode(m[i][j], x) || !std::isfinite(x)) s.fail(key, bad);
      out(i, j) = x;
    }
  }
  return out;
}

std::vector<double> number_list(const YamlSection& s, const std::string& key, const std::string& bad) {
  const YAML::Node d = s.node()[key];
  if (d && !d.IsSequence()) s.fail(key, bad);
  const Eigen::VectorXd v = s.numbers(key, d ? static_cast<int>(d.size()) : 0);
  return {v.data(), v.data() + v.size()};
}

// The key a validate() message is about: the message starts with the field's name.
std::string key_of(const std::string& what, const std::vector<std::string>& keys, const std::string& fallback) {
  for (const std::string& k : keys)
    if (what.rfind(k, 0) == 0) return k;
  return fallback;
}

tracker::LensModel read_lens(const YamlSection& top) {
  tracker::LensModel lens;
  lens.camera_matrix = matrix3(top, "camera_matrix", "'camera_matrix' must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]] (three lists of three numbers)");
  lens.dist_coeffs = number_list(top, "dist_coeffs", "'dist_coeffs' must be a list of numbers (k1, k2, p1, p2[, k3 ...])");
  try {
    lens.validate();
  } catch (const std::invalid_argument& e) {
    top.fail(key_of(e.what(), {"dist_coeffs"}, "camera_matrix"), e.what());
  }
  return lens;
}

void read_planar(const YamlSection& top, tracker::CameraCalibration& c) {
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
  if (top.has("camera_matrix") != top.has("dist_coeffs"))
    top.fail(top.has("camera_matrix") ? "camera_matrix" : "dist_coeffs", "camera_matrix and dist_coeffs must be given together");
  if (top.has("camera_matrix")) c.lens = read_lens(top);
}

tracker::PerspectiveCamera read_camera(const std::string& file, const YAML::Node& node, const std::string& where) {
  const YamlSection s(file, node, where, kCameraKeys);
  tracker::PerspectiveCamera cam;
  cam.name = s.text_or("name", "");
  if (s.has("image_size_px")) {
    const Eigen::VectorXd v = s.numbers("image_size_px", 2);
    if (!(v[0] >= 1 && v[1] >= 1 && v[0] == std::floor(v[0]) && v[1] == std::floor(v[1]) && v[0] < 1e6 && v[1] < 1e6))
      s.fail("image_size_px", "'" + where + ".image_size_px' must be [width, height], two positive whole numbers of pixels");
    cam.image_size = cv::Size(static_cast<int>(v[0]), static_cast<int>(v[1]));
  }
  cam.camera_matrix = matrix3(s, "camera_matrix", "'" + where + ".camera_matrix' must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (three lists of three numbers)");
  cam.dist_coeffs = number_list(s, "dist_coeffs", "'" + where + ".dist_coeffs' must be a list of 0, 4, 5, 8, 12 or 14 numbers (k1, k2, p1, p2[, k3 ...])");
  cam.rotation = matrix3(s, "rotation", "'" + where + ".rotation' must be a 3 x 3 rotation (world -> camera), three lists of three numbers");
  const Eigen::VectorXd t = s.numbers("translation_m", 3);
  cam.translation_m = {t[0], t[1], t[2]};
  try {
    cam.validate();
  } catch (const std::invalid_argument& e) {
    const std::string k = key_of(e.what(), {"camera_matrix", "dist_coeffs", "rotation", "translation_m", "image_size"}, "camera_matrix");
    s.fail(k == "image_size" ? "image_size_px" : k, where + "." + e.what());
  }
  return cam;
}

void read_cameras(const YamlSection& top, tracker::CameraCalibration& c) {
  for (const std::string& k : kPlanarKeys)
    if (top.has(k))
      top.fail(k, "'" + k + "' belongs to the planar form (origin_px, metres_per_px, x_axis_deg); a calibration with 'cameras:' "
                    "must not have it" + (k == "camera_matrix" || k == "dist_coeffs" || k == "image_size_px" ? " (it goes in each camera)" : ""));
  const YAML::Node list = top.node()["cameras"];
  const std::string what = "'cameras' must be a list of 1 camera (perspective) or 2 (a stereo pair, camera 1 first)";
  if (!list.IsSequence() || list.size() < 1) top.fail("cameras", what);
  if (list.size() > 2) throw InputError(top.file(), list[2].Mark().line + 1, what + ", not " + std::to_string(list.size()));
  for (size_t i = 0; i < list.size(); ++i)
    c.cameras.push_back(read_camera(top.file(), list[i], "cameras[" + std::to_string(i + 1) + "]"));
}

// The shortest text that reads back as the same double.
std::string num(double x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

std::string matrix_text(const cv::Matx33d& m) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) s += std::string(i ? ", " : "") + "[" + num(m(i, 0)) + ", " + num(m(i, 1)) + ", " + num(m(i, 2)) + "]";
  return s + "]";
}

std::string list_text(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

// A YAML double-quoted scalar.
std::string quoted(const std::string& text) {
  std::string s = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') {
      s += '\\';
      s += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", static_cast<unsigned char>(ch));
      s += b;
    } else {
      s += ch;
    }
  }
  return s + "\"";
}

void write_cameras(std::ostream& o, const std::vector<tracker::PerspectiveCamera>& cameras) {
  o << "cameras:\n";
  for (const tracker::PerspectiveCamera& c : cameras) {
    std::string lead = "  - ";
    const auto line = [&](const std::string& key, const std::string& value) {
      o << lead << key << ": " << value << "\n";
      lead = "    ";
    };
    if (!c.name.empty()) line("name", quoted(c.name));
    if (c.image_size.width > 0) line("image_size_px", "[" + std::to_string(c.image_size.width) + ", " + std::to_string(c.image_size.height) + "]");
    line("camera_matrix", matrix_text(c.camera_matrix));
    line("dist_coeffs", list_text(c.dist_coeffs));
    line("rotation", matrix_text(c.rotation));
    line("translation_m", "[" + num(c.translation_m[0]) + ", " + num(c.translation_m[1]) + ", " + num(c.translation_m[2]) + "]");
  }
}

}  // namespace

tracker::CameraCalibration read_calibration(const std::string& file) {
  std::vector<std::string> allowed = kPlanarKeys;
  allowed.insert(allowed.end(), {"cameras", "reprojection_rms_px", "square_m", "scale_std_m_per_px", "point_std_px", "distance_m",
                                 "distance_std_m", "points_px"});
  const YamlSection top(file, load_yaml_file(file), "", allowed);
  tracker::CameraCalibration c;
  if (top.has("cameras")) read_cameras(top, c);
  else read_planar(top, c);
  if (top.has("reprojection_rms_px")) {
    c.reprojection_rms_px = top.number("reprojection_rms_px");
    if (!(*c.reprojection_rms_px >= 0)) top.fail("reprojection_rms_px", "'reprojection_rms_px' must be a number >= 0");
  }
  if (top.has("square_m")) top.positive("square_m");
  if (top.has("distance_m")) top.positive("distance_m");
  for (const char* k : {"scale_std_m_per_px", "point_std_px", "distance_std_m"})
    if (top.has(k) && !(top.number(k) >= 0)) top.fail(k, std::string("'") + k + "' must be a number >= 0");
  if (top.has("points_px")) {
    const YAML::Node p = top.node()["points_px"];
    const std::string bad = "'points_px' must be [[u1, v1], [u2, v2]] (two pairs of pixel positions)";
    if (!p.IsSequence() || p.size() != 2) top.fail("points_px", bad);
    for (size_t i = 0; i < 2; ++i)
      for (size_t j = 0; j < (p[i].IsSequence() && p[i].size() == 2 ? 2u : 0u); ++j) {
        double x = 0;
        if (!p[i][j].IsScalar() || !YAML::convert<double>::decode(p[i][j], x) || !std::isfinite(x)) top.fail("points_px", bad);
      }
    if (!p[0].IsSequence() || p[0].size() != 2 || !p[1].IsSequence() || p[1].size() != 2) top.fail("points_px", bad);
  }
  return c;
}

std::string calibration_yaml(const tracker::CameraCalibration& c, const std::string& comment, const std::string& extra) {
  std::ostringstream o;
  if (!comment.empty()) o << "# " << comment << "\n";
  if (c.is_perspective()) {
    write_cameras(o, c.cameras);
  } else {
    o << "origin_px: [" << num(c.planar.origin_px.x) << ", " << num(c.planar.origin_px.y) << "]\n"
      << "metres_per_px: " << num(c.planar.metres_per_px) << "\nx_axis_deg: " << num(c.planar.x_axis_deg) << "\n";
    if (c.lens) o << "camera_matrix: " << matrix_text(c.lens->camera_matrix) << "\ndist_coeffs: " << list_text(c.lens->dist_coeffs) << "\n";
  }
  if (c.reprojection_rms_px) o << "reprojection_rms_px: " << num(*c.reprojection_rms_px) << "\n";
  o << extra;
  return o.str();
}

}  // namespace flexid::app
