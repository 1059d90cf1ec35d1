// `--window T0,T1` of identify and fit: the part of a track between two of its times.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "track_csv.h"

namespace flexid::app {

struct TimeWindow {
  double t0_s = 0.0, t1_s = 0.0;  ///< T0 < T1, in the track's t_s [s]
};

/// "T0,T1" (seconds, T0 < T1, finite); an InputError naming `--window` otherwise.
TimeWindow parse_time_window(const std::string& text);

/// The rows with T0 <= t_s <= T1, every column kept (frame numbers too: a gap stays a gap); an
/// InputError naming the file when fewer than 2 rows are left.
TrackTable window_rows(const TrackTable& track, const TimeWindow& window);

/// The free decay a fit should use when the record is more than one (identify/free_decays.h on
/// whichever of `columns` moves most): the longest, when it starts with a release after more than
/// half a period at rest or after another event, or ends at another event; else none (the record
/// is one free decay from its start). *why says what was found.
std::optional<TimeWindow> detected_free_decay(const TrackTable& track, const std::vector<std::string>& columns,
                                              std::string* why);

}  // namespace flexid::app
