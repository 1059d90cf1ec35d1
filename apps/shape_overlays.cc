#include "shape_overlays.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibration_yaml.h"
#include "experiment_yaml.h"
#include "flexid/ancf/experiment.h"
#include "plate_yaml.h"

namespace flexid::app {

namespace {
nlohmann::json read_json_or_null(const std::string& file) {
  if (file.empty()) return nullptr;
  std::ifstream in(file);
  if (!in) return nullptr;
  return nlohmann::json::parse(in, nullptr, false);  // a discarded (invalid) parse is null-like
}

double number(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>()
                                                                : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

FittedBeam read_fitted_beam(const std::string& fit_json, const std::string& identify_json) {
  FittedBeam f;
  const nlohmann::json fit = read_json_or_null(fit_json), id = read_json_or_null(identify_json);
  f.youngs_modulus_pa = number(fit, "youngs_modulus_pa");
  f.alpha_per_s = number(fit, "alpha_per_s");
  if (id.is_object() && id.contains("modes") && id["modes"].is_array() && !id["modes"].empty())
    f.f1_hz = number(id["modes"][0], "f_hz");
  return f;
}

report::ShapeOverlays beam_shape_overlays(const std::string& experiment_yaml, const std::string& calibration_yaml,
                                          const FittedBeam& fitted, int instants) {
  report::ShapeOverlays out;
  try {
    if (experiment_yaml.empty() || calibration_yaml.empty())
      throw std::runtime_error("needs the experiment and calibration");
    if (is_plate_experiment(experiment_yaml))
      throw std::runtime_error("the plate's shapes are not drawn yet (beam experiments only)");
    ancf::CantileverExperiment ex = read_experiment(experiment_yaml);
    const tracker::CameraCalibration cal = read_calibration(calibration_yaml);
    const ancf::CantileverModel model(ex.beam);
    ancf::Parameters<double> p = model.nominal_parameters();
    std::string which = "the experiment's parameters";
    if (std::isfinite(fitted.youngs_modulus_pa)) {
      p.stiffness_factor = fitted.youngs_modulus_pa / ex.beam.youngs_modulus_pa;
      which = "the fitted E";
      if (std::isfinite(fitted.alpha_per_s)) {
        p.alpha_per_s = fitted.alpha_per_s;
        which += " and alpha";
      }
    }
    const double period = std::isfinite(fitted.f1_hz) && fitted.f1_hz > 0 ? 1.0 / fitted.f1_hz : 1.0;
    ex.simulation.duration_s = std::min(ex.simulation.duration_s, period * 1.0001);
    std::vector<Eigen::VectorXd> shapes;
    const ancf::MarkerPath<double> path = ancf::simulate_marker<double>(model, ex, p, nullptr, &shapes);
    if (path.t_s.empty() || shapes.size() != path.t_s.size()) throw std::runtime_error("the simulation gave no shapes");
    const int n = std::max(instants, 2);
    for (int k = 0; k < n; ++k) {
      const double t = period * k / (n - 1);
      size_t best = 0;
      for (size_t i = 0; i < path.t_s.size(); ++i)
        if (std::abs(path.t_s[i] - t) < std::abs(path.t_s[best] - t)) best = i;
      std::vector<cv::Point2d> line;
      for (const Eigen::Vector2d& w : model.centreline(shapes[best], 8)) line.push_back(cal.world_to_image({w.x(), w.y()}));
      char label[32];
      std::snprintf(label, sizeof label, "t = %.3f s", path.t_s[best]);
      out.instants.push_back({path.t_s[best], label, {line}});
    }
    out.description = "simulated centrelines (" + which + ") at " + std::to_string(n) + " instants over one period";
  } catch (const std::exception& e) {
    out.instants.clear();
    out.problem = e.what();
  }
  return out;
}

}  // namespace flexid::app
