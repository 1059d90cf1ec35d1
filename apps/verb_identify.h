// flexid identify: modes, damping, Young's modulus and Rayleigh constants from a TRACK.csv.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment_yaml.h"
#include "flexid/identify/warning.h"
#include "track_csv.h"

namespace flexid::app {

struct IdentifyArgs {
  std::string track;       ///< TRACK.csv
  std::string signal = "y_m";
  std::string experiment;  ///< experiment.yaml; empty: no E, no large-amplitude check against the length
  std::string output;      ///< ID.json; empty: stdout
  std::string window;      ///< "T0,T1": only the frames with T0 <= t_s <= T1; empty: all
};

/// ID.json's content for one signal of a track (in memory: `flexid run` passes the track it made),
/// the warnings, and the summary line for stderr. Throws InputError naming the track's file.
struct IdentifyResult {
  nlohmann::json json;
  std::vector<identify::Warning> warnings;
  std::string summary;
  bool trusted() const { return identify::trusted(warnings); }
};
/// With find_decays, the free decays of the signal are found (identify/free_decays.h): ID.json lists
/// them under `segments`, and the result is the longest one's.
IdentifyResult identify_track(const TrackTable& track, const std::string& signal, const ExperimentFile* experiment,
                              bool find_decays = true);

/// Reads the track, identifies, writes ID.json (interface.md plus extra keys) atomically.
/// Throws InputError on bad input (no valid samples, a missing column, no oscillation, ...), and
/// UntrustedResult after writing when a result cannot be trusted (exit code 3).
void run_identify(const IdentifyArgs& args);

}  // namespace flexid::app
