// flexid identify: modes, damping, Young's modulus and Rayleigh constants from a TRACK.csv.
#pragma once

#include <string>

namespace flexid::app {

struct IdentifyArgs {
  std::string track;       ///< TRACK.csv
  std::string signal = "y_m";
  std::string experiment;  ///< experiment.yaml; empty: no E, no large-amplitude check against the length
  std::string output;      ///< ID.json; empty: stdout
};

/// Reads the track, identifies, writes ID.json (interface.md plus extra keys) atomically.
/// Throws InputError on bad input (no valid samples, a missing column, no oscillation, ...).
void run_identify(const IdentifyArgs& args);

}  // namespace flexid::app
