#include "calls.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "atomic_file.h"
#include "calibration_yaml.h"
#include "convert.h"
#include "edit_distance.h"
#include "fit_yaml.h"
#include "flexid/ancf/errors.h"
#include "flexid/ancf/simulate.h"
#include "inputs.h"
#include "input_error.h"
#include "option_checks.h"
#include "verb_fit.h"
#include "verb_identify.h"
#include "verb_run.h"
#include "verb_track.h"

namespace flexid::python {

namespace {

py::object untrusted_category = py::none();

// A progress report: the callback, when given, with a stage name or a fraction done (GIL held).
void report(const py::object& progress, const py::object& what) {
  if (!progress.is_none()) progress(what);
}

// A Python warning of the untrusted category (an error when the warning filters say so).
void warn_untrusted(const std::string& reason) {
  if (reason.empty()) return;
  PyObject* category = untrusted_category.is_none() ? PyExc_UserWarning : untrusted_category.ptr();
  if (PyErr_WarnEx(category, ("untrusted result: " + reason).c_str(), 2) < 0) throw py::error_already_set();
}

// The command line's range check of a numeric option, with the keyword's name.
void check_option(const std::string& name, double value, CLI::Validator v) {
  std::ostringstream text;
  text << py::repr(py::float_(value)).cast<std::string>();
  std::string s = std::floor(value) == value && std::isfinite(value) && std::abs(value) < 1e15
                      ? std::to_string(static_cast<long long>(value))
                      : text.str();
  const std::string err = v(s);
  if (!err.empty()) throw py::value_error(name + ": " + err);
}

template <int D>
py::dict path_to_python(const ancf::MarkerPath<double, D>& path) {
  static const char* kPos[] = {"x_m", "y_m", "z_m"};
  static const char* kVel[] = {"vx_m_s", "vy_m_s", "vz_m_s"};
  py::dict d;
  d["t_s"] = to_numpy(path.t_s);
  std::vector<double> column(path.size());
  for (int c = 0; c < D; ++c) {
    for (size_t i = 0; i < path.size(); ++i) column[i] = path.position_m[i][c];
    d[kPos[c]] = to_numpy(column);
  }
  for (int c = 0; c < D; ++c) {
    for (size_t i = 0; i < path.size(); ++i) column[i] = path.velocity_m_s[i][c];
    d[kVel[c]] = to_numpy(column);
  }
  return d;
}

py::dict track_table_to_python(const app::TrackTable& t) {
  Columns c;
  c.names = t.header;
  c.values = t.columns;
  return to_python(c);
}

nlohmann::json read_json_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

void set_untrusted_warning(py::object category) { untrusted_category = std::move(category); }

py::dict simulate(py::object experiment, py::object progress) {
  return guarded([&] {
    const app::ExperimentFile f = read_experiment(experiment);
    report(progress, py::str("simulate"));
    py::dict out = std::visit(
        [&](const auto& ex) {
          auto path = [&] {
            py::gil_scoped_release unlocked;
            try {
              return ancf::simulate_marker(ex);
            } catch (const ancf::SimulationError& e) {
              throw app::InputError(f.path, e.what());  // as `flexid simulate` says it
            }
          }();
          return path_to_python(path);
        },
        f.experiment);
    report(progress, py::float_(1.0));
    return out;
  });
}

py::dict identify(py::object track, const std::string& signal, py::object experiment, py::object progress) {
  return guarded([&] {
    const app::TrackTable table = read_track(track);
    std::optional<app::ExperimentFile> ex;
    if (!experiment.is_none()) ex = read_experiment(experiment);
    report(progress, py::str("identify"));
    const app::IdentifyResult r = [&] {
      py::gil_scoped_release unlocked;
      return app::identify_track(table, signal, ex ? &*ex : nullptr);
    }();
    report(progress, py::float_(1.0));
    py::dict out = to_python(r.json);
    warn_untrusted(identify::untrusted_reason(r.warnings));
    return out;
  });
}

py::dict fit(py::object experiment, py::object track, const FitOptions& o, py::object progress) {
  return guarded([&] {
    app::FitArgs a;
    const std::vector<std::string> known = app::fit_unknown_options();
    for (const std::string& u : o.unknowns) {
      if (std::find(known.begin(), known.end(), u) == known.end()) {
        const std::string near = app::nearest_name(u, known);
        throw py::value_error("unknowns: no unknown '" + u + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                              "; the fit's optional unknowns are " + app::join_names(known));
      }
      a.fit_unknowns.insert(u);
    }
    if (o.time_shift) check_option("time_shift", *o.time_shift, app::check::finite());
    if (o.max_time_shift) check_option("max_time_shift", *o.max_time_shift, app::check::non_negative());
    if (o.loss_scale) check_option("loss_scale", *o.loss_scale, app::check::positive());
    if (o.max_iterations) check_option("max_iterations", static_cast<double>(*o.max_iterations), app::check::whole_at_least(1));
    a.initial_time_shift_s = o.time_shift;
    a.max_time_shift_s = o.max_time_shift;
    a.loss_scale_m = o.loss_scale;
    a.loss = o.loss;
    if (o.max_iterations) a.max_iterations = static_cast<int>(*o.max_iterations);
    a.no_estimates = !o.estimates;
    const app::ExperimentFile ex = read_experiment(experiment);
    std::optional<tracker::CameraCalibration> cal;
    if (!o.calibration.is_none()) {
      a.calibration = path_of(o.calibration, "calibration");
      cal = app::read_calibration(a.calibration);
    }
    const app::TrackTable table = read_track(track);
    report(progress, py::str("fit"));
    std::string trace;
    const app::FitRun f = [&] {
      py::gil_scoped_release unlocked;
      app::FitRun run = app::fit_track(ex, table, cal, a);
      std::ostringstream t;
      app::write_trace(t, run);
      trace = t.str();
      return run;
    }();
    report(progress, py::float_(1.0));
    py::dict out = to_python(f.json);
    out["trace"] = to_python(parse_numeric_csv(trace));
    warn_untrusted(identify::untrusted_reason(f.summary.warnings));
    return out;
  });
}

namespace {

// One footage path, or camera 1's and camera 2's from a list or tuple of two (second empty for one).
std::pair<std::string, std::string> footage_paths(const py::object& footage) {
  if (!py::isinstance<py::list>(footage) && !py::isinstance<py::tuple>(footage)) return {path_of(footage, "footage"), ""};
  const py::sequence s = py::reinterpret_borrow<py::sequence>(footage);
  if (s.size() != 2)
    throw py::value_error("footage: a list of footage paths holds two (camera 1's, camera 2's), not " + std::to_string(s.size()));
  return {path_of(s[0], "footage"), path_of(s[1], "footage")};
}

// The oblique-disk correction's target options (none given: none set).
template <class Args>
void set_target(std::optional<double> diameter_m, std::optional<double> ring, Args* a) {
  if (diameter_m) {
    check_option("target_diameter_m", *diameter_m, app::check::positive());
    a->target_diameter_m = *diameter_m;
  }
  if (ring) {
    check_option("target_ring", *ring, app::check::number_in(0.0, 1.0, false, true));
    a->target_ring = *ring;
    a->target_ring_given = true;
  }
}

}  // namespace

py::dict track(py::object footage, const TrackOptions& o, py::object progress) {
  return guarded([&] {
    app::TrackArgs a;
    std::tie(a.video, a.video2) = footage_paths(footage);
    set_target(o.target_diameter_m, o.target_ring, &a);
    if (!o.calibration.is_none()) a.calibration = path_of(o.calibration, "calibration");
    if (o.fps) check_option("fps", *o.fps, app::check::positive());
    check_option("targets", static_cast<double>(o.targets), app::check::whole_at_least(1));
    check_option("patch", static_cast<double>(o.patch), app::check::whole_at_least(5));
    check_option("min_quality", o.min_quality, app::check::number_in(0.0, 1.0, false, true));
    a.fps = o.fps.value_or(0.0);
    a.method = o.method;
    a.polarity = o.polarity;
    const auto exact = [](double x) { return py::repr(py::float_(x)).cast<std::string>(); };
    for (const auto& s : o.seeds) a.seeds.push_back(exact(s.first) + "," + exact(s.second));
    if (o.roi) {
      for (size_t k = 0; k < o.roi->size(); ++k) a.roi += (k ? "," : "") + exact((*o.roi)[k]);
      if (a.roi.empty()) a.roi = ",";  // an empty rectangle is refused like a malformed one
    }
    a.targets = static_cast<int>(o.targets);
    a.patch_px = static_cast<int>(o.patch);
    a.min_quality = o.min_quality;
    a.partial = o.partial;
    a.progress = false;
    report(progress, py::str("track"));
    if (!progress.is_none())
      a.on_frame = [&progress](long done, long total) {  // frames done so far, of total (-1: unknown)
        if (done % 50 != 0 || done == total) return;  // the end is reported once, below
        py::gil_scoped_acquire locked;
        report(progress, py::float_(total > 0 ? static_cast<double>(done) / static_cast<double>(total) : -1.0));
      };
    const app::TrackTable table = [&] {
      py::gil_scoped_release unlocked;
      const app::TrackResult r = app::track_to_csv(a);
      std::istringstream in(r.csv);
      return app::parse_track_csv(in, a.video);
    }();
    report(progress, py::float_(1.0));
    return track_table_to_python(table);
  });
}

py::dict run(py::object footage, py::object experiment, py::object calibration, py::object out,
             std::optional<double> fps, const std::string& title, const StereoOptions& stereo, py::object progress) {
  return guarded([&] {
    app::RunArgs a;
    std::tie(a.video, a.video2) = footage_paths(footage);
    set_target(stereo.target_diameter_m, stereo.target_ring, &a);
    a.calibration = path_of(calibration, "calibration");
    a.out = path_of(out, "out");
    if (fps) check_option("fps", *fps, app::check::positive());
    a.fps = fps.value_or(0.0);
    a.title = title;
    if (py::isinstance<py::dict>(experiment)) {
      // The run's folder keeps the experiment it ran, checked by the same reader first.
      read_experiment(experiment);
      std::filesystem::create_directories(a.out);
      a.experiment = (std::filesystem::path(a.out) / "experiment.yaml").string();
      app::write_file_atomically(a.experiment, experiment_yaml_text(experiment));
    } else {
      a.experiment = path_of(experiment, "experiment (a path or a dict)");
    }
    report(progress, py::str("run"));
    if (!progress.is_none())
      a.on_stage = [&progress](const std::string& stage) {
        py::gil_scoped_acquire locked;
        report(progress, py::str(stage));
      };
    const app::RunResult r = [&] {
      py::gil_scoped_release unlocked;
      return app::run_pipeline(a);
    }();
    report(progress, py::float_(1.0));
    if (!r.ok)
      throw app::InputError(a.video, "the " + r.failed_stage + " stage failed (" + r.error + "); the files of the stages " +
                                         "before it and the report are in " + a.out);
    namespace fs = std::filesystem;
    const fs::path dir(a.out);
    py::dict d;
    py::list stages;
    for (const auto& s : r.stages)
      stages.append(py::dict(py::arg("name") = s.name, py::arg("state") = s.state, py::arg("message") = s.message,
                             py::arg("seconds") = s.seconds));
    d["stages"] = stages;
    d["report"] = py::str(r.report.html);
    d["track"] = track_table_to_python(app::read_track_csv((dir / "track.csv").string()));
    d["identify"] = to_python(read_json_file(dir / "identify.json"));
    py::dict fit = to_python(read_json_file(dir / "fit.json"));
    std::ifstream trace(dir / "trace.csv");
    fit["trace"] = to_python(parse_numeric_csv(std::string(std::istreambuf_iterator<char>(trace), {})));
    d["fit"] = fit;
    warn_untrusted(app::untrusted_summary(r));
    return d;
  });
}

}  // namespace flexid::python
