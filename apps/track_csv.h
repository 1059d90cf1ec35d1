// TRACK.csv (interface.md) read strictly: every problem is an InputError naming the file, the line
// and the column.
#pragma once

#include <istream>
#include <map>
#include <string>
#include <vector>

namespace flexid::app {

/// The columns of a TRACK.csv by name; an empty cell is NaN. Rows are frames in order.
struct TrackTable {
  std::string file;
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> columns;

  size_t rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }
  bool has(const std::string& name) const { return columns.count(name) != 0; }
  /// The column is there and has a value in at least one frame.
  bool has_values(const std::string& name) const;
  /// Row i is flagged `repeated` (a column `repeated` holding 1 there: the frame repeats the previous one).
  bool repeated(size_t i) const;
  /// A column; throws InputError naming the file, the column, the nearest name and the header when it is absent.
  const std::vector<double>& column(const std::string& name) const;
};

/// The samples of one signal column: the frames with quality > 0 and a value, not flagged repeated,
/// in order (a repeated frame is a missing sample, not a stop of the motion).
struct Samples {
  std::vector<double> t_s;
  std::vector<double> value;
  std::vector<long> frame;      ///< the frame number of each sample
  size_t skipped_frames = 0;    ///< frames left out (quality 0, an empty cell, or repeated)
  size_t repeated_frames = 0;   ///< of those, the frames flagged repeated
};

/// Reads and checks a TRACK.csv: header `frame,t_s,...` with the columns of interface.md (extra
/// columns allowed), the same number of cells on every line, numbers or empty cells only (a NaN or
/// infinity written out is an error), frame numbers and t_s increasing, quality in [0, 1].
TrackTable read_track_csv(const std::string& file);
/// The same checks on a TRACK.csv's text (`flexid run` parses the track it wrote); `file` names it in errors.
TrackTable parse_track_csv(std::istream& in, const std::string& file);

/// The valid samples of `signal` (e.g. "y_m"); an InputError when the column is missing.
Samples valid_samples(const TrackTable& track, const std::string& signal);

/// "no column 'u_pix' (did you mean 'u_px'?); the header has frame, t_s, ...": the nearest name
/// when it is at most 2 edits away, and every column of `header`.
std::string missing_column_message(const std::string& name, const std::vector<std::string>& header);

/// Why `signal` has no valid sample: an x_m or y_m empty in every frame of a track with pixels
/// is a track made without a calibration (the hint: --signal u_px / v_px, or track with one).
std::string no_samples_message(const TrackTable& track, const std::string& signal);

}  // namespace flexid::app
