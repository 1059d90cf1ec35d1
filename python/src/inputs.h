// The module's inputs read by the verbs' readers: an experiment (a path, or a dict written to YAML
// and read by the same reader as a file), a track (a path, or a dict of arrays written as TRACK.csv's
// text and parsed by the same parser), and errors as ValueError with the verbs' one-line messages.
#pragma once

#include <string>

#include <pybind11/pybind11.h>

#include "experiment_yaml.h"
#include "track_csv.h"

namespace flexid::python {

namespace py = pybind11;

/// The names errors give to inputs that came as dicts (docs/python.md).
inline const char* const kExperimentDict = "experiment (dict)";
inline const char* const kTrackDict = "track (dict)";

/// A str or os.PathLike as a path; ValueError naming `what` otherwise.
std::string path_of(py::handle p, const std::string& what);

/// A dict of experiment.yaml's keys as YAML text (yaml-cpp's emitter); ValueError on a value that
/// YAML cannot hold.
std::string experiment_yaml_text(py::handle dict);

/// experiment: a path or a dict (read from a temporary copy; errors then name kExperimentDict).
app::ExperimentFile read_experiment(py::handle experiment);

/// track: a path (read_track_csv) or a dict {column: 1-D array} (parse_track_csv of its CSV text).
app::TrackTable read_track(py::handle track);

/// A one-line error message as the module raises it: newlines as spaces, and a dict track's
/// "track (dict):N:" as its row (N - 2) or, for the header (N = 1), no number.
std::string module_message(std::string message);

/// Runs f; any C++ exception but Python's own becomes ValueError(module_message(what)).
template <class F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::exception& e) {
    throw py::value_error(module_message(e.what()));
  }
}

}  // namespace flexid::python
