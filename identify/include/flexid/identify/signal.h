// A measured signal on a frame grid, with gaps, and its gap-free segments.
#pragma once

#include <cstddef>
#include <vector>

namespace flexid::identify {

/// Samples of one signal at frame numbers on a uniform clock, t_s = frame * step (frames may be
/// missing: a gap is simply an absent frame, never a filled-in value). Frames strictly increasing.
struct Signal {
  std::vector<double> t_s;     ///< sample times [s]
  std::vector<double> value;   ///< the signal [its unit, e.g. m]
  std::vector<long> frame;     ///< frame numbers
};

/// A run of consecutive frames [first, first + count) in the sample arrays.
struct Segment {
  size_t first = 0;
  size_t count = 0;
};

/// The structure of a signal's clock: the sampling step and its gap-free segments.
struct SignalLayout {
  double step_s = 0.0;                 ///< sampling interval: t span / frame span (the median of
                                       ///< t diff / frame diff when one departs from it by > 1 %)
  std::vector<Segment> segments;       ///< maximal runs of consecutive frames, in order
  long missing_frames = 0;             ///< frames absent between the first and the last sample
  size_t longest_segment() const;      ///< index into segments of the longest one
};

/// Checks the signal (equal lengths, finite values, increasing frames and times, at least 2
/// samples) and splits it into segments. Throws std::invalid_argument with what is wrong.
SignalLayout analyse_layout(const Signal& signal);

}  // namespace flexid::identify
