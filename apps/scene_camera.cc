#include "scene_camera.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace flexid::app {

namespace {
cv::Point3d cv3(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

SceneCamera::SceneCamera(const tracker::CameraCalibration& calibration, std::function<cv::Point2d(cv::Point2d)> lens,
                         size_t camera)
    : calibration_(calibration), camera_(camera), lens_(std::move(lens)) {
  if (perspective() && camera_ >= calibration_.cameras.size())
    throw std::invalid_argument("SceneCamera: camera " + std::to_string(camera_ + 1) + " of a calibration with " +
                                std::to_string(calibration_.cameras.size()));
}

cv::Point2d SceneCamera::render_pixel(const Eigen::Vector3d& w) const {
  if (perspective()) return perspective_camera().project(cv3(w));
  return calibration_.planar.world_to_pixel({w.x(), w.y()});
}

cv::Point2d SceneCamera::footage_pixel(const Eigen::Vector3d& w) const {
  return perspective() ? render_pixel(w) : lens_(render_pixel(w));
}

// The target's disk and ring as 64-gons in the marker frame's t-n plane, projected: the image of a
// circle seen obliquely (an ellipse, whose centre is not the image of the disk's centre).
void SceneCamera::add_target(const ancf::Frame& f, const TargetLook& look, tracker::RenderScene* s) const {
  const double outer = 0.5 * look.diameter_m, inner = outer * (1.0 - look.ring);
  if (!perspective()) {
    tracker::RenderTarget t;
    const double mpp = calibration_.planar.metres_per_px;
    t.centre_px = render_pixel(f.origin_m);
    t.outer_radius_px = outer / mpp;
    t.inner_radius_px = inner / mpp;
    s->targets.push_back(t);
    return;
  }
  const tracker::RenderTarget defaults;
  for (const auto& [radius, intensity] : {std::pair{outer, defaults.ring_intensity}, std::pair{inner, defaults.disk_intensity}}) {
    tracker::RenderPolygon p;
    p.intensity = intensity;
    for (int k = 0; k < 64; ++k) {
      const double a = 2.0 * M_PI * k / 64;
      p.points_px.push_back(render_pixel(f.origin_m + radius * (std::cos(a) * f.t + std::sin(a) * f.n)));
    }
    s->overlays.push_back(p);
  }
}

tracker::RenderScene SceneCamera::scene(const StructureGeometry& g, const TargetLook& look) const {
  tracker::RenderScene s;
  std::vector<size_t> order(g.faces.size());
  std::iota(order.begin(), order.end(), size_t{0});
  if (perspective()) {
    // Far faces first (the painter's algorithm on the faces' mean depths).
    const tracker::PerspectiveCamera& cam = perspective_camera();
    std::vector<double> depth(g.faces.size(), 0.0);
    for (size_t i = 0; i < g.faces.size(); ++i) {
      for (const Eigen::Vector3d& p : g.faces[i].points) depth[i] += cam.depth_m(cv3(p));
      depth[i] /= static_cast<double>(g.faces[i].points.size());
    }
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return depth[a] > depth[b]; });
  }
  for (size_t i : order) {
    tracker::RenderPolygon p;
    p.intensity = g.faces[i].intensity;
    for (const Eigen::Vector3d& w : g.faces[i].points) p.points_px.push_back(render_pixel(w));
    s.polygons.push_back(p);
  }
  for (const StructureGeometry::Line& l : g.lines) {
    tracker::RenderPolyline line;
    line.intensity = l.intensity;
    const Eigen::Vector3d mid = l.points[l.points.size() / 2];
    line.width_px = perspective() ? l.width_m * perspective_camera().pixels_per_metre(cv3(mid))
                                  : l.width_m / calibration_.planar.metres_per_px;
    for (const Eigen::Vector3d& w : l.points) line.points_px.push_back(render_pixel(w));
    s.polylines.push_back(line);
  }
  add_target(g.target, look, &s);
  return s;
}

}  // namespace flexid::app
