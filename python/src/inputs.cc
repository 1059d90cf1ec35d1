#include "inputs.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pybind11/numpy.h>
#include <yaml-cpp/yaml.h>

#include "input_error.h"

namespace flexid::python {

namespace {

void emit_value(YAML::Emitter& out, py::handle v, const std::string& where);

void emit_map(YAML::Emitter& out, py::handle d, const std::string& where) {
  out << YAML::BeginMap;
  for (auto kv : py::reinterpret_borrow<py::dict>(d)) {
    if (!py::isinstance<py::str>(kv.first))
      throw py::value_error(std::string(kExperimentDict) + ": keys must be strings, not " +
                            py::repr(kv.first).cast<std::string>() + (where.empty() ? "" : " in '" + where + "'"));
    const std::string key = kv.first.cast<std::string>();
    out << YAML::Key << key << YAML::Value;
    emit_value(out, kv.second, where.empty() ? key : where + "." + key);
  }
  out << YAML::EndMap;
}

// A Python float as YAML: its shortest exact form (repr), .nan and .inf as YAML writes them.
std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return py::repr(py::float_(x)).cast<std::string>();
}

void emit_value(YAML::Emitter& out, py::handle h, const std::string& where) {
  const py::object v = py::reinterpret_borrow<py::object>(h);
  if (v.is_none()) {
    out << YAML::Null;
  } else if (py::isinstance<py::bool_>(v)) {
    out << v.cast<bool>();
  } else if (py::isinstance<py::str>(v)) {
    out << YAML::DoubleQuoted << v.cast<std::string>();
  } else if (py::isinstance<py::dict>(v)) {
    emit_map(out, v, where);
  } else if (py::isinstance<py::array>(v) || py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    const py::list items = py::isinstance<py::array>(v) ? py::list(v.attr("tolist")()) : py::list(v);
    out << YAML::Flow << YAML::BeginSeq;
    for (auto e : items) emit_value(out, e, where);
    out << YAML::EndSeq;
  } else if (py::hasattr(v, "__index__")) {  // int, numpy integers
    out << py::str(v.attr("__index__")()).cast<std::string>();
  } else if (py::hasattr(v, "__float__")) {  // float, numpy floats
    out << yaml_number(v.cast<double>());
  } else {
    throw py::value_error(std::string(kExperimentDict) + ": '" + where + "': a value of type " +
                          py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>() +
                          " cannot be written to YAML (numbers, strings, booleans, lists and dicts can)");
  }
}

// A temporary file removed when this goes out of scope.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& text) {
    std::string name = (std::filesystem::temp_directory_path() / "flexid-experiment-XXXXXX.yaml").string();
    const int fd = ::mkstemps(name.data(), 5);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file in " + std::filesystem::temp_directory_path().string());
    ::close(fd);
    path_ = name;
    std::ofstream(path_) << text;
  }
  ~TemporaryFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// `path` and `path:LINE` in a message replaced by `label` (the line of a generated file means nothing).
std::string replace_path(std::string msg, const std::string& path, const std::string& label) {
  for (size_t at = msg.find(path); at != std::string::npos; at = msg.find(path, at + label.size())) {
    size_t end = at + path.size();
    if (end < msg.size() && msg[end] == ':') {
      size_t d = end + 1;
      while (d < msg.size() && std::isdigit(static_cast<unsigned char>(msg[d]))) ++d;
      if (d > end + 1 && d < msg.size() && msg[d] == ':') end = d;
    }
    msg.replace(at, end - at, label);
  }
  return msg;
}

// A dict's columns as TRACK.csv's text: every number in its shortest exact form, NaN as an empty cell.
std::string track_csv_text(const py::dict& d) {
  std::vector<std::string> names;
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> cols;
  for (auto kv : d) {
    if (!py::isinstance<py::str>(kv.first))
      throw py::value_error(std::string(kTrackDict) + ": column names must be strings, not " + py::repr(kv.first).cast<std::string>());
    names.push_back(kv.first.cast<std::string>());
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(kv.second);
    } catch (const py::error_already_set&) {
    }
    if (!a || a.ndim() != 1)
      throw py::value_error(std::string(kTrackDict) + ": column '" + names.back() + "' must be a 1-D array of numbers");
    if (!cols.empty() && a.shape(0) != cols.front().shape(0))
      throw py::value_error(std::string(kTrackDict) + ": column '" + names.back() + "' has " + std::to_string(a.shape(0)) +
                            " values where '" + names.front() + "' has " + std::to_string(cols.front().shape(0)));
    cols.push_back(a);
  }
  std::string text;
  for (size_t c = 0; c < names.size(); ++c) text += (c ? "," : "") + names[c];
  text += "\n";
  const py::ssize_t rows = cols.empty() ? 0 : cols.front().shape(0);
  char cell[40];
  for (py::ssize_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < cols.size(); ++c) {
      const double x = cols[c].data()[r];
      if (c) text += ',';
      if (std::isnan(x)) continue;
      std::snprintf(cell, sizeof cell, "%.17g", x);
      text += cell;
    }
    text += '\n';
  }
  return text;
}

}  // namespace

std::string path_of(py::handle p, const std::string& what) {
  if (py::isinstance<py::str>(p)) return p.cast<std::string>();
  if (py::hasattr(p, "__fspath__")) return py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>();
  throw py::value_error(what + " must be a path (str or os.PathLike), not " +
                        py::str(py::type::handle_of(p).attr("__name__")).cast<std::string>());
}

std::string experiment_yaml_text(py::handle dict) {
  YAML::Emitter out;
  emit_map(out, dict, "");
  return std::string(out.c_str()) + "\n";
}

app::ExperimentFile read_experiment(py::handle experiment) {
  if (!py::isinstance<py::dict>(experiment)) return app::read_experiment_file(path_of(experiment, "experiment (a path or a dict)"));
  const TemporaryFile file(experiment_yaml_text(experiment));
  try {
    app::ExperimentFile f = app::read_experiment_file(file.path());
    f.path = kExperimentDict;
    return f;
  } catch (const std::exception& e) {
    throw py::value_error(module_message(replace_path(e.what(), file.path(), kExperimentDict)));
  }
}

app::TrackTable read_track(py::handle track) {
  if (!py::isinstance<py::dict>(track)) {
    const std::string path = path_of(track, "track (a path or a dict of arrays)");
    py::gil_scoped_release unlocked;
    return app::read_track_csv(path);
  }
  std::istringstream in(track_csv_text(py::reinterpret_borrow<py::dict>(track)));
  return app::parse_track_csv(in, kTrackDict);
}

std::string module_message(std::string m) {
  for (char& c : m)
    if (c == '\n') c = ' ';
  const std::string label = std::string(kTrackDict) + ":";
  if (m.compare(0, label.size(), label) != 0) return m;
  size_t d = label.size();
  while (d < m.size() && std::isdigit(static_cast<unsigned char>(m[d]))) ++d;
  if (d == label.size() || d >= m.size() || m[d] != ':') return m;
  const long line = std::strtol(m.c_str() + label.size(), nullptr, 10);
  const std::string where = line >= 2 ? std::string(kTrackDict) + " row " + std::to_string(line - 2) : kTrackDict;
  return where + m.substr(d);
}

}  // namespace flexid::python
