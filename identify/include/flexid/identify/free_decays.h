// The free decays in a record: where the motion starts (the hand letting go of a tip held still),
// where a decay ends (the signal sinking into the noise, or another event - a touch, a second
// pluck - making it grow again), so that each free decay is analysed on its own.
#pragma once

#include <string>
#include <vector>

#include "flexid/identify/signal.h"

namespace flexid::identify {

struct FreeDecayOptions {
  /// Motion is a departure from the rest level by more than this many noise standard deviations.
  double motion_threshold_noise = 8.0;
  /// A decay has sunk into the noise when its amplitude stays below this many noise stds.
  double floor_threshold_noise = 5.0;
  /// Another event: the amplitude (half the range over one period) grows to more than this factor
  /// of its smallest value since the decay began (beats of two modes with amplitude ratio r vary it
  /// by (1 + r) / (1 - r): 2.5 leaves r < 0.43 alone).
  double event_growth = 2.5;
  double min_cycles = 3.0;  ///< shorter decays are not reported (unless no decay is longer: the longest)
};

struct FreeDecay {
  size_t first = 0, count = 0;  ///< samples [first, first + count) of the signal
  /// A release's start_s is its estimated instant (between frames: the departure from rest grows as
  /// c (t - t_r)^2, fitted over the first period / 20), the decay's first sample the first at or
  /// after it; otherwise start_s is that sample's time.
  double start_s = 0.0, end_s = 0.0;
  std::string start;  ///< "record start", "release" (the motion from rest) or
                      ///< "after an event" (where the motion that ended the previous decay is largest)
  std::string end;    ///< "record end", "noise floor" or "another event"
};

struct FreeDecays {
  double noise_std = 0.0;  ///< from the second differences (robust: median absolute value)
  double period_s = 0.0;   ///< the mean-crossing period the windows are sized by (0: none found)
  std::vector<FreeDecay> decays;  ///< in time order; at least one (the whole record) when any motion
  size_t longest() const;  ///< index of the one with the most samples
};

/// The free decays of `signal` (at least 16 samples). Amplitudes: half the range of the samples in
/// windows of one period, half a period apart. Without a period, one decay: the whole record.
/// Throws std::invalid_argument for a signal analyse_layout refuses.
FreeDecays find_free_decays(const Signal& signal, const FreeDecayOptions& options = {});

}  // namespace flexid::identify
