#include "structure_geometry.h"

#include <cmath>
#include <utility>

namespace flexid::app {

namespace {

Eigen::Vector3d planar(const Eigen::Vector2d& p) { return {p.x(), p.y(), 0.0}; }

// The six faces of a box centred at c with half sizes h along the axes of frame f.
void add_box(const ancf::Frame& f, const Eigen::Vector3d& c, const Eigen::Vector3d& h, double intensity,
             StructureGeometry* g) {
  const Eigen::Vector3d axis[3] = {f.t * h[0], f.n * h[1], f.w * h[2]};
  for (int a = 0; a < 3; ++a)
    for (int side : {-1, 1}) {
      const Eigen::Vector3d& u = axis[(a + 1) % 3];
      const Eigen::Vector3d& v = axis[(a + 2) % 3];
      const Eigen::Vector3d o = c + side * axis[a];
      g->faces.push_back({{o - u - v, o + u - v, o + u + v, o - u + v}, intensity});
    }
}

}  // namespace

StructureGeometry structure_geometry(const ancf::CantileverModel& model, const Eigen::VectorXd& q,
                                     const GeometryLook& look) {
  StructureGeometry g;
  // The clamp: two blocks around the root, 40 mm back along the clamp direction, 30 mm tall.
  const double ca = model.spec().clamp_angle_rad;
  const Eigen::Vector2d t0(std::cos(ca), std::sin(ca)), n0(-t0.y(), t0.x());
  StructureGeometry::Face clamp;
  clamp.intensity = 0.18;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-0.04, -0.015), Eigen::Vector2d(0.0, -0.015),
                                   Eigen::Vector2d(0.0, 0.015), Eigen::Vector2d(-0.04, 0.015)})
    clamp.points.push_back(planar(c.x() * t0 + c.y() * n0));
  g.faces.push_back(clamp);
  // The tip body: a rectangle in the tip frame, centred on its centre of mass.
  const Eigen::Vector4d tip = q.tail<4>();
  const Eigen::Vector2d r = tip.head<2>(), tt = tip.tail<2>().normalized(), nn(-tt.y(), tt.x());
  if (const auto& body = model.spec().tip_body) {
    const Eigen::Vector2d c = r + body->com_offset_m.x() * tt + body->com_offset_m.y() * nn;
    StructureGeometry::Face box;
    box.intensity = 0.3;
    const double hl = 0.5 * look.tip_length_m, hh = 0.5 * look.tip_height_m;
    for (const auto& [x, y] : {std::pair{-hl, -hh}, std::pair{hl, -hh}, std::pair{hl, hh}, std::pair{-hl, hh}})
      box.points.push_back(planar(c + x * tt + y * nn));
    g.faces.push_back(box);
  }
  // The beam: its deformed centreline at its real width in the bending plane.
  const ancf::CrossSection& s = model.spec().section;
  StructureGeometry::Line beam;
  beam.width_m = s.shape == ancf::CrossSection::Shape::kCircle ? s.diameter_m : s.thickness_m;
  beam.intensity = 0.12;
  for (const Eigen::Vector2d& p : model.centreline(q, 8)) beam.points.push_back(planar(p));
  g.lines.push_back(beam);
  g.target = model.marker_frame(q);
  return g;
}

StructureGeometry structure_geometry(const ancf::PlateModel& model, const Eigen::VectorXd& q, const GeometryLook& look) {
  StructureGeometry g;
  const ancf::PlateSpec& s = model.spec();
  // The clamp: a block 40 mm deep behind the clamped edge, 30 mm tall, as wide as the plate.
  add_box(ancf::Frame{}, Eigen::Vector3d(-0.02, 0.0, 0.0), Eigen::Vector3d(0.02, 0.015, 0.5 * s.width_m + 0.005), 0.18,
          &g);
  // The mid-surface as cells of the surface grid.
  const int per = 4, nv = s.elements_y * per + 1, nu = s.elements_x * per + 1;
  const std::vector<Eigen::Vector3d> grid = model.surface_points(q, per);
  for (int i = 0; i + 1 < nu; ++i)
    for (int j = 0; j + 1 < nv; ++j) {
      auto at = [&](int a, int b) { return grid[static_cast<size_t>(a) * nv + b]; };
      g.faces.push_back({{at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}, 0.45});
    }
  if (const auto& body = s.tip_body) {
    const ancf::Frame f = model.tip_frame(q);
    add_box(f, f.point(body->com_offset_m),
            0.5 * Eigen::Vector3d(look.tip_length_m, look.tip_height_m, look.tip_depth_m), 0.3, &g);
  }
  g.target = model.marker_frame(q);
  return g;
}

}  // namespace flexid::app
