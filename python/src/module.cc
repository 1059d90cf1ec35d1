// `import flexid`: the verbs of the command line as Python functions (docs/python.md).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "calls.h"

namespace py = pybind11;
using namespace pybind11::literals;
using flexid::python::FitOptions;
using flexid::python::TrackOptions;

namespace {

py::dict fit_entry(py::object experiment, py::object track, py::object calibration, std::vector<std::string> unknowns,
                   std::optional<double> time_shift, std::optional<double> max_time_shift, std::string loss,
                   std::optional<double> loss_scale, std::optional<long long> max_iterations, bool estimates,
                   py::object progress) {
  FitOptions o;
  o.calibration = std::move(calibration);
  o.unknowns = std::move(unknowns);
  o.time_shift = time_shift;
  o.max_time_shift = max_time_shift;
  o.loss = std::move(loss);
  o.loss_scale = loss_scale;
  o.max_iterations = max_iterations;
  o.estimates = estimates;
  return flexid::python::fit(std::move(experiment), std::move(track), o, std::move(progress));
}

py::dict track_entry(py::object footage, py::object calibration, std::optional<double> fps, std::string method,
                     std::string polarity, std::vector<std::pair<double, double>> seeds,
                     std::optional<std::vector<double>> roi, long long targets, long long patch, double min_quality,
                     bool partial, std::optional<double> target_diameter_m, std::optional<double> target_ring,
                     py::object progress) {
  TrackOptions o;
  o.target_diameter_m = target_diameter_m;
  o.target_ring = target_ring;
  o.calibration = std::move(calibration);
  o.fps = fps;
  o.method = std::move(method);
  o.polarity = std::move(polarity);
  o.seeds = std::move(seeds);
  o.roi = std::move(roi);
  o.targets = targets;
  o.patch = patch;
  o.min_quality = min_quality;
  o.partial = partial;
  return flexid::python::track(std::move(footage), o, std::move(progress));
}

py::dict run_entry(py::object footage, py::object experiment, py::object calibration, py::object out,
                   std::optional<double> fps, const std::string& title, std::optional<double> target_diameter_m,
                   std::optional<double> target_ring, py::object progress) {
  return flexid::python::run(std::move(footage), std::move(experiment), std::move(calibration), std::move(out), fps, title,
                             {target_diameter_m, target_ring}, std::move(progress));
}

}  // namespace

PYBIND11_MODULE(flexid, m) {
  m.doc() = "flexid: high-speed footage of a clamped beam or plate to material and damping parameters. "
            "The command line's verbs as functions; see docs/python.md.";
  m.attr("__version__") = FLEXID_VERSION;
  py::object warning = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("flexid.UntrustedResultWarning",
                                "A result was computed but cannot be trusted (the JSON's \"trusted\": false).",
                                PyExc_UserWarning, nullptr));
  m.attr("UntrustedResultWarning") = warning;
  flexid::python::set_untrusted_warning(warning);

  m.def("simulate", &flexid::python::simulate, "experiment"_a, py::kw_only(), "progress"_a = py::none(),
        "ANCF simulation of an experiment (a path to experiment.yaml or a dict of its keys), as `flexid simulate`.\n"
        "Returns SIM.csv's columns as float64 arrays: t_s, x_m, y_m (z_m for a plate), vx_m_s, vy_m_s (vz_m_s).");
  m.def("identify", &flexid::python::identify, "track"_a, py::kw_only(), "signal"_a = "y_m",
        "experiment"_a = py::none(), "progress"_a = py::none(),
        "Modes, damping, E and Rayleigh constants of one column of a track (a TRACK.csv path or a dict of arrays), "
        "as `flexid identify`. Returns ID.json's keys (numeric arrays as float64 arrays).");
  m.def("fit", &fit_entry, "experiment"_a, "track"_a, py::kw_only(), "calibration"_a = py::none(),
        "unknowns"_a = std::vector<std::string>{}, "time_shift"_a = py::none(), "max_time_shift"_a = py::none(),
        "loss"_a = "", "loss_scale"_a = py::none(), "max_iterations"_a = py::none(), "estimates"_a = true,
        "progress"_a = py::none(),
        "E and alpha (and the optional unknowns) matched to a track, as `flexid fit`. Returns FIT.json's keys and "
        "'trace': TRACE.csv's columns as float64 arrays.");
  m.def("track", &track_entry, "footage"_a, py::kw_only(), "calibration"_a = py::none(), "fps"_a = py::none(),
        "method"_a = "target", "polarity"_a = "auto", "seeds"_a = std::vector<std::pair<double, double>>{},
        "roi"_a = py::none(), "targets"_a = 1, "patch"_a = 21, "min_quality"_a = 0.7, "partial"_a = false,
        "target_diameter_m"_a = py::none(), "target_ring"_a = py::none(), "progress"_a = py::none(),
        "The target's path in footage (a video, an image folder or a Photron .cih; or [LEFT, RIGHT] with a stereo "
        "calibration), as `flexid track`. Returns TRACK.csv's columns as float64 arrays (empty cells as NaN).");
  m.def("run", &run_entry, "footage"_a, py::kw_only(), "experiment"_a, "calibration"_a, "out"_a,
        "fps"_a = py::none(), "title"_a = "", "target_diameter_m"_a = py::none(), "target_ring"_a = py::none(),
        "progress"_a = py::none(),
        "Track, identify, fit and report, as `flexid run` (footage: one path, or [LEFT, RIGHT] with a stereo "
        "calibration), into the folder `out`. Returns 'stages', 'report', 'track', 'identify' and 'fit' (with its "
        "'trace').");
}
