#include "shape_overlays.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibration_yaml.h"
#include "experiment_yaml.h"
#include "flexid/ancf/simulate.h"
#include "structure_geometry.h"

namespace flexid::app {

namespace {
nlohmann::json read_json_or_null(const std::string& file) {
  if (file.empty()) return nullptr;
  std::ifstream in(file);
  if (!in) return nullptr;
  return nlohmann::json::parse(in, nullptr, false);  // a discarded (invalid) parse is null-like
}

// The outline of a structure at q in footage pixels: the geometry's lines, or the boundary of the
// plate's mid-surface (the faces that are cells of it: all but the clamp's and the tip body's).
template <class Model>
std::vector<std::vector<cv::Point2d>> outline_px(const Model& model, const Eigen::VectorXd& q,
                                                 const tracker::CameraCalibration& cal) {
  auto px = [&](const Eigen::Vector3d& w) { return cal.world_to_image(cv::Point3d(w.x(), w.y(), w.z())); };
  std::vector<std::vector<cv::Point2d>> out;
  if constexpr (Model::kDim == 2) {
    for (const StructureGeometry::Line& l : structure_geometry(model, q, GeometryLook{}).lines) {
      out.emplace_back();
      for (const Eigen::Vector3d& w : l.points) out.back().push_back(px(w));
    }
  } else {
    const int per = 4, nu = model.spec().elements_x * per + 1, nv = model.spec().elements_y * per + 1;
    const std::vector<Eigen::Vector3d> grid = model.surface_points(q, per);
    std::vector<cv::Point2d> ring;
    auto at = [&](int i, int j) { return px(grid[static_cast<size_t>(i) * nv + j]); };
    for (int i = 0; i < nu; ++i) ring.push_back(at(i, 0));
    for (int j = 1; j < nv; ++j) ring.push_back(at(nu - 1, j));
    for (int i = nu - 2; i >= 0; --i) ring.push_back(at(i, nv - 1));
    for (int j = nv - 2; j >= 0; --j) ring.push_back(at(0, j));
    out.push_back(ring);
  }
  return out;
}

template <class Model>
report::ShapeOverlays overlays_of(ancf::Experiment<Model> ex, const tracker::CameraCalibration& cal,
                                  const FittedValues& fitted, int instants) {
  report::ShapeOverlays out;
  const Model model(ex.structure);
  ancf::Parameters<double> p = model.nominal_parameters();
  std::string which = "the experiment's parameters";
  if (std::isfinite(fitted.youngs_modulus_pa)) {
    p.stiffness_factor = fitted.youngs_modulus_pa / ex.structure.reference_youngs_modulus_pa();
    which = "the fitted E";
    if (std::isfinite(fitted.alpha_per_s)) {
      p.alpha_per_s = fitted.alpha_per_s;
      which += " and alpha";
    }
  }
  const double period = std::isfinite(fitted.f1_hz) && fitted.f1_hz > 0 ? 1.0 / fitted.f1_hz : 1.0;
  ex.simulation.duration_s = std::min(ex.simulation.duration_s, period * 1.0001);
  std::vector<Eigen::VectorXd> shapes;
  const auto path = ancf::simulate_marker(model, ex, p, nullptr, &shapes);
  if (path.t_s.empty() || shapes.size() != path.t_s.size()) throw std::runtime_error("the simulation gave no shapes");
  const int n = std::max(instants, 2);
  for (int k = 0; k < n; ++k) {
    const double t = period * k / (n - 1);
    size_t best = 0;
    for (size_t i = 0; i < path.t_s.size(); ++i)
      if (std::abs(path.t_s[i] - t) < std::abs(path.t_s[best] - t)) best = i;
    char label[32];
    std::snprintf(label, sizeof label, "t = %.3f s", path.t_s[best]);
    out.instants.push_back({path.t_s[best], label, outline_px(model, shapes[best], cal)});
  }
  out.description = std::string("simulated ") + (Model::kDim == 2 ? "centrelines" : "outlines of the plate") + " (" +
                    which + ") at " + std::to_string(n) + " instants over one period";
  return out;
}

double number(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>()
                                                                : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

FittedValues read_fitted_values(const std::string& fit_json, const std::string& identify_json) {
  FittedValues f;
  const nlohmann::json fit = read_json_or_null(fit_json), id = read_json_or_null(identify_json);
  f.youngs_modulus_pa = number(fit, "youngs_modulus_pa");
  f.alpha_per_s = number(fit, "alpha_per_s");
  if (id.is_object() && id.contains("modes") && id["modes"].is_array() && !id["modes"].empty())
    f.f1_hz = number(id["modes"][0], "f_hz");
  return f;
}

report::ShapeOverlays shape_overlays(const std::string& experiment_yaml, const std::string& calibration_yaml,
                                     const FittedValues& fitted, int instants) {
  try {
    if (experiment_yaml.empty() || calibration_yaml.empty())
      throw std::runtime_error("needs the experiment and calibration");
    return shape_overlays(read_experiment_file(experiment_yaml).experiment, read_calibration(calibration_yaml), fitted,
                          instants);
  } catch (const std::exception& e) {
    report::ShapeOverlays out;
    out.problem = e.what();
    return out;
  }
}

report::ShapeOverlays shape_overlays(const ancf::AnyExperiment& experiment, const tracker::CameraCalibration& cal,
                                     const FittedValues& fitted, int instants) {
  try {
    return std::visit([&](const auto& e) { return overlays_of(e, cal, fitted, instants); }, experiment);
  } catch (const std::exception& e) {
    report::ShapeOverlays out;
    out.problem = e.what();
    return out;
  }
}

}  // namespace flexid::app
