// What a camera sees of a structure at one instant, in the world frame: the beam's centreline at its
// width or the plate's surface, the clamp, the tip body, and the frame of the target on the marker.
// Used by `flexid synth` to render footage and by the report to draw simulated shapes over a frame.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "flexid/ancf/cantilever_model.h"
#include "flexid/ancf/frame.h"
#include "flexid/ancf/plate_model.h"

namespace flexid::app {

/// How the bodies that the model does not describe are drawn (the clamp's and the tip body's size).
struct GeometryLook {
  double tip_length_m = 0.020;  ///< the tip body along the tip tangent t
  double tip_height_m = 0.012;  ///< along the tip normal n
  double tip_depth_m = 0.012;   ///< along w (the plate's tip body only)
};

struct StructureGeometry {
  struct Face {
    std::vector<Eigen::Vector3d> points;  ///< a closed planar polygon [m]
    double intensity = 0.2;               ///< 0 black .. 1 full scale
  };
  struct Line {
    std::vector<Eigen::Vector3d> points;  ///< a polyline [m]
    double width_m = 0.001;
    double intensity = 0.12;
  };
  std::vector<Face> faces;  ///< drawn first, in this order (planar view) or far to near (perspective)
  std::vector<Line> lines;  ///< drawn over the faces
  ancf::Frame target;       ///< the marker's frame: the target disk lies in its t-n plane
};

/// The beam in the x-y plane (z = 0): the clamp (40 mm x 30 mm behind the root), the tip body as a
/// rectangle centred on its centre of mass, the centreline (8 points per element) at the beam's
/// width in the bending plane.
StructureGeometry structure_geometry(const ancf::CantileverModel& model, const Eigen::VectorXd& q,
                                     const GeometryLook& look);
/// The plate: the clamp as a block behind the clamped edge, the deformed mid-surface as 4 x 4 cells
/// per element, the tip body as a box centred on its centre of mass.
StructureGeometry structure_geometry(const ancf::PlateModel& model, const Eigen::VectorXd& q, const GeometryLook& look);

}  // namespace flexid::app
