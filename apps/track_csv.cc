#include "track_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "edit_distance.h"
#include "input_error.h"

namespace flexid::app {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  cells.push_back(cur);
  return cells;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}
}  // namespace

std::string missing_column_message(const std::string& name, const std::vector<std::string>& header) {
  const std::string near = nearest_name(name, header);
  return "no column '" + name + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
         "; the header has " + join_names(header);
}

bool TrackTable::has_values(const std::string& name) const {
  auto it = columns.find(name);
  if (it == columns.end()) return false;
  for (double v : it->second)
    if (!std::isnan(v)) return true;
  return false;
}

bool TrackTable::repeated(size_t i) const {
  auto it = columns.find("repeated");
  return it != columns.end() && i < it->second.size() && it->second[i] == 1.0;
}

const std::vector<double>& TrackTable::column(const std::string& name) const {
  auto it = columns.find(name);
  if (it == columns.end()) throw InputError(file, 1, missing_column_message(name, header));
  return it->second;
}

TrackTable read_track_csv(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file, "no such file");
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot be read");
  return parse_track_csv(in, file);
}

TrackTable parse_track_csv(std::istream& in, const std::string& file) {
  TrackTable t;
  t.file = file;
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, 1, "empty file: expected the header frame,t_s,...");
  for (auto& h : split(line)) t.header.push_back(trim(h));
  for (const char* required : {"frame", "t_s", "quality"}) {
    bool found = false;
    for (auto& h : t.header) found |= h == required;
    if (!found) throw InputError(file, 1, std::string("the header has no column '") + required + "'");
  }
  std::vector<std::vector<double>*> cols;
  for (auto& h : t.header) {
    if (h.empty() || t.columns.count(h)) throw InputError(file, 1, "empty or repeated column name '" + h + "'");
    cols.push_back(&t.columns[h]);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.header.size())
      throw InputError(file, lineno, std::to_string(cells.size()) + " cells where the header has " +
                                         std::to_string(t.header.size()));
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string s = trim(cells[c]);
      if (s.empty()) {
        cols[c]->push_back(nan);
        continue;
      }
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(s.c_str(), &end);
      if (end != s.c_str() + s.size() || errno == ERANGE)
        throw InputError(file, lineno, "column '" + t.header[c] + "': '" + s + "' is not a number");
      if (!std::isfinite(x))
        throw InputError(file, lineno, "column '" + t.header[c] + "': '" + s +
                                           "' is not finite (leave the cell empty for a frame without a value)");
      cols[c]->push_back(x);
    }
  }
  const auto& frame = t.columns["frame"];
  const auto& ts = t.columns["t_s"];
  const auto& q = t.columns["quality"];
  const auto rep_it = t.columns.find("repeated");
  const std::vector<double>* rep = rep_it == t.columns.end() ? nullptr : &rep_it->second;
  if (frame.empty()) throw InputError(file, "no samples: the file has a header and no rows");
  for (size_t i = 0; i < frame.size(); ++i) {
    const int ln = static_cast<int>(i) + 2;
    if (std::isnan(frame[i]) || std::isnan(ts[i]) || std::isnan(q[i]))
      throw InputError(file, ln, "frame, t_s and quality must not be empty");
    // 2^53: every integer below it is exact in a double and fits a long.
    if (!(frame[i] >= 0.0 && frame[i] < 9007199254740992.0 && frame[i] == std::floor(frame[i])))
      throw InputError(file, ln, "frame must be a whole number from 0 to 2^53");
    if (q[i] < 0.0 || q[i] > 1.0) throw InputError(file, ln, "quality must be in [0, 1]");
    if (rep && !std::isnan((*rep)[i]) && (*rep)[i] != 0.0 && (*rep)[i] != 1.0)
      throw InputError(file, ln, "repeated must be 0 or 1");
    if (i > 0 && !(frame[i] > frame[i - 1])) throw InputError(file, ln, "frame numbers must increase");
    if (i > 0 && !(ts[i] > ts[i - 1])) throw InputError(file, ln, "t_s must increase");
  }
  return t;
}

Samples valid_samples(const TrackTable& track, const std::string& signal) {
  const auto& v = track.column(signal);
  const auto& q = track.column("quality");
  const auto& t = track.column("t_s");
  const auto& f = track.column("frame");
  Samples s;
  for (size_t i = 0; i < v.size(); ++i) {
    const bool repeated = track.repeated(i);
    s.repeated_frames += repeated;
    if (q[i] > 0.0 && !std::isnan(v[i]) && !repeated) {
      s.t_s.push_back(t[i]);
      s.value.push_back(v[i]);
      s.frame.push_back(static_cast<long>(f[i]));
    } else {
      ++s.skipped_frames;
    }
  }
  return s;
}

std::string no_samples_message(const TrackTable& track, const std::string& signal) {
  const bool world = signal == "x_m" || signal == "y_m";
  if (world && track.has(signal) && !track.has_values(signal) && track.has_values("u_px") &&
      track.has_values("v_px")) {
    const bool y = signal == "y_m";
    return "'" + signal + "' is empty in every frame: the track has no calibration; analyse the pixels with --signal " +
           (y ? "v_px (v is the vertical image axis, the analogue of y)" : "u_px (u is the horizontal image axis)") +
           ", or track again with `flexid track --calibration CAL.yaml`";
  }
  return "no valid samples of '" + signal + "' (every frame has quality 0 or an empty cell)";
}

}  // namespace flexid::app
