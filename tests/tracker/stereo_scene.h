// Two perspective cameras 1.5 m from a ring target moving on a known 3D path (its disk in a plane of
// normal +z), for the stereo tests: each view drawn by the production renderer (tracker/render.h)
// from the target's rim projected through that camera (as `flexid synth` draws a target through a
// perspective camera), so each view shows the true, obliquely foreshortened image of the disk.
#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flexid/tracker/perspective_camera.h"
#include "flexid/tracker/render.h"
#include "flexid/tracker/video_writer.h"

namespace flexid::tracker::test {

inline cv::Vec3d unit3(const cv::Vec3d& v) { return v * (1.0 / cv::norm(v)); }

/// A camera at `centre` looking at the world origin, image v roughly along world -y.
inline PerspectiveCamera stereo_camera(const std::string& name, const cv::Vec3d& centre, cv::Size size, std::vector<double> dist) {
  const cv::Vec3d z = unit3(-centre), down(0, -1, 0);
  const cv::Vec3d y = unit3(down - down.dot(z) * z), x = y.cross(z);
  PerspectiveCamera c;
  c.name = name;
  c.image_size = size;
  c.camera_matrix = cv::Matx33d(5000, 0, 0.5 * (size.width - 1), 0, 5000, 0.5 * (size.height - 1), 0, 0, 1);
  c.dist_coeffs = std::move(dist);
  c.rotation = {x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]};
  c.translation_m = -(c.rotation * centre);
  c.validate();
  return c;
}

/// The pair: 1.5 m from the origin, 26-28 degrees off the plane's normal, 0.75 m apart; f = 5000 px
/// (0.30 mm per pixel at the target).
inline std::pair<PerspectiveCamera, PerspectiveCamera> stereo_pair(cv::Size size) {
  return {stereo_camera("left", {-0.35, 0.55, 1.35}, size, {-0.2, 0.5, 0.0, 0.0, 0.0}),
          stereo_camera("right", {0.40, 0.50, 1.30}, size, {0.15, -0.3, 0.0, 0.0, 0.0})};
}

/// The target's centre at frame i (fps 500): a damped 3D oscillation of +-12 x 8 x 5 mm.
inline cv::Point3d stereo_path(int i) {
  const double t = i / 500.0, e = std::exp(-t / 0.2), ph = 2 * M_PI * 9.0 * t;
  return {0.012 * e * std::cos(ph), 0.008 * e * std::sin(ph + 0.5), 0.005 * e * std::sin(2 * ph)};
}

/// One frame of one camera: the dark ring (outer radius 15 mm) and the light disk (10.5 mm) as
/// 256-gons of the projected rim, in the plane z = X.z.
inline cv::Mat render_view(const FrameRenderer& r, const PerspectiveCamera& c, const cv::Point3d& x, long frame) {
  RenderScene s;
  for (const auto& [radius, intensity] : {std::pair{0.015, 0.05}, std::pair{0.0105, 0.95}}) {
    RenderPolygon p;
    p.intensity = intensity;
    for (int k = 0; k < 256; ++k) {
      const double a = 2 * M_PI * k / 256;
      p.points_px.push_back(c.project(x + cv::Point3d(radius * std::cos(a), radius * std::sin(a), 0.0)));
    }
    s.overlays.push_back(p);
  }
  return r.render({s}, frame, frame / 500.0);
}

inline std::string yaml_row(const cv::Matx33d& m, int i) {
  char b[200];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", m(i, 0), m(i, 1), m(i, 2));
  return b;
}

/// A `cameras:` entry of calibration.yaml.
inline std::string camera_entry(const PerspectiveCamera& c) {
  std::ostringstream o;
  char b[200];
  o << "  - name: " << c.name << "\n    image_size_px: [" << c.image_size.width << ", " << c.image_size.height << "]\n";
  o << "    camera_matrix: [" << yaml_row(c.camera_matrix, 0) << ", " << yaml_row(c.camera_matrix, 1) << ", " << yaml_row(c.camera_matrix, 2)
    << "]\n    dist_coeffs: [";
  for (size_t i = 0; i < c.dist_coeffs.size(); ++i) o << (i ? ", " : "") << c.dist_coeffs[i];
  o << "]\n    rotation: [" << yaml_row(c.rotation, 0) << ", " << yaml_row(c.rotation, 1) << ", " << yaml_row(c.rotation, 2) << "]\n";
  std::snprintf(b, sizeof b, "    translation_m: [%.17g, %.17g, %.17g]\n", c.translation_m[0], c.translation_m[1], c.translation_m[2]);
  o << b;
  return o.str();
}

/// Writes `frames` frames of each view as PNG folders and the stereo calibration; returns the truth.
inline std::vector<cv::Point3d> write_stereo_footage(const std::string& left, const std::string& right, const std::string& yaml,
                                                     int frames, cv::Size size) {
  RenderOptions ro;
  ro.size = size;
  const FrameRenderer r(ro);
  const auto [c1, c2] = stereo_pair(size);
  std::ofstream(yaml) << "cameras:\n" << camera_entry(c1) << camera_entry(c2);
  FootageWriter w1(left, 500.0, size, 8), w2(right, 500.0, size, 8);
  std::vector<cv::Point3d> truth;
  for (int i = 0; i < frames; ++i) {
    truth.push_back(stereo_path(i));
    w1.write(render_view(r, c1, truth.back(), i));
    w2.write(render_view(r, c2, truth.back(), i));
  }
  w1.commit();
  w2.commit();
  return truth;
}

}  // namespace flexid::tracker::test
