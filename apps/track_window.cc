#include "track_window.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "input_error.h"

namespace flexid::app {

namespace {
bool parse_number(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(*v);
}
}  // namespace

TimeWindow parse_time_window(const std::string& text) {
  const size_t comma = text.find(',');
  TimeWindow w;
  if (comma == std::string::npos || !parse_number(text.substr(0, comma), &w.t0_s) ||
      !parse_number(text.substr(comma + 1), &w.t1_s) || !(w.t0_s < w.t1_s))
    throw InputError("--window", "must be T0,T1 in seconds with T0 < T1 (e.g. 0.52,6.0), not '" + text + "'");
  return w;
}

TrackTable window_rows(const TrackTable& track, const TimeWindow& w) {
  const std::vector<double>& t = track.column("t_s");
  TrackTable out;
  out.file = track.file;
  out.header = track.header;
  for (const auto& c : track.columns) out.columns[c.first];
  for (size_t i = 0; i < track.rows(); ++i) {
    if (!(t[i] >= w.t0_s && t[i] <= w.t1_s)) continue;
    for (const auto& c : track.columns) out.columns[c.first].push_back(c.second[i]);
  }
  if (out.rows() < 2) {
    std::ostringstream s;
    s << "--window " << w.t0_s << "," << w.t1_s << " holds " << out.rows() << " frame(s) of the track (t_s "
      << (t.empty() ? 0.0 : t.front()) << " to " << (t.empty() ? 0.0 : t.back()) << " s)";
    throw InputError(track.file, s.str());
  }
  return out;
}

}  // namespace flexid::app
