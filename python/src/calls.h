// The module's functions: each reads its inputs with the verbs' readers, calls the verb's library
// function with the GIL released, and returns the verb's output as Python values (docs/python.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

namespace flexid::python {

namespace py = pybind11;

/// The options of flexid.fit, named like the command line's (docs/formats.md, `flexid fit`).
struct FitOptions {
  py::object calibration = py::none();
  std::vector<std::string> unknowns;
  std::optional<double> time_shift, max_time_shift, loss_scale;
  std::string loss;
  std::optional<long long> max_iterations;
  bool estimates = true;
};

/// The options of flexid.track (`flexid track`). `footage` in track and run: one path, or a list or
/// tuple of two (camera 1's, camera 2's) with a stereo calibration.
struct TrackOptions {
  py::object calibration = py::none();
  std::optional<double> fps;
  std::string method = "target", polarity = "auto";
  std::vector<std::pair<double, double>> seeds;
  std::optional<std::vector<double>> roi;
  long long targets = 1, patch = 21;
  double min_quality = 0.7;
  bool partial = false;
  std::optional<double> target_diameter_m;  ///< two footages: the oblique-disk correction's target
  std::optional<double> target_ring;
};

/// The two-camera options of flexid.run (`flexid run LEFT RIGHT`).
struct StereoOptions {
  std::optional<double> target_diameter_m, target_ring;
};

py::dict simulate(py::object experiment, py::object progress);
py::dict identify(py::object track, const std::string& signal, py::object experiment, py::object progress);
py::dict fit(py::object experiment, py::object track, const FitOptions& options, py::object progress);
py::dict track(py::object footage, const TrackOptions& options, py::object progress);
py::dict run(py::object footage, py::object experiment, py::object calibration, py::object out,
             std::optional<double> fps, const std::string& title, const StereoOptions& stereo, py::object progress);

/// The warning category of an untrusted result (flexid.UntrustedResultWarning), set by the module.
void set_untrusted_warning(py::object category);

}  // namespace flexid::python
