#include "track_window.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "flexid/identify/free_decays.h"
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

std::optional<TimeWindow> detected_free_decay(const TrackTable& track, const std::vector<std::string>& columns,
                                              std::string* why) {
  Samples best;
  double best_var = -1.0;
  for (const std::string& c : columns) {
    if (!track.has_values(c)) continue;
    Samples s = valid_samples(track, c);
    if (s.value.size() < 16) continue;
    double m = 0.0, v = 0.0;
    for (double x : s.value) m += x / static_cast<double>(s.value.size());
    for (double x : s.value) v += (x - m) * (x - m);
    if (v > best_var) best_var = v, best = std::move(s);
  }
  if (best_var < 0.0) return std::nullopt;
  identify::FreeDecays d;
  try {
    d = identify::find_free_decays({best.t_s, best.value, best.frame});
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  const identify::FreeDecay& h = d.decays[d.longest()];
  const bool held = h.start == "release" && h.start_s - best.t_s.front() > 0.5 * d.period_s;
  if (!held && h.start != "after an event" && h.end != "another event") return std::nullopt;
  std::ostringstream s;
  s << d.decays.size() << " free decay(s) found; the fit uses the longest, " << h.start_s << " s (" << h.start
    << ") to " << h.end_s << " s (" << h.end << ")";
  *why = s.str();
  return TimeWindow{h.start_s, h.end_s};
}

}  // namespace flexid::app
