// flexid calibrate --stereo LEFT RIGHT --square-m S [--board CxR] [--world-view K] -o STEREO.yaml:
// a stereo pair (interface.md's `cameras:` with two entries) from synchronous checkerboard views.
#pragma once

#include <string>

namespace flexid::app {

struct StereoCalibrateArgs {
  std::string left, right;  ///< camera 1's and camera 2's footage (image folders or videos)
  double square_m = 0.0;
  std::string board = "9x6";
  long world_view = -1;     ///< frame whose board pose is the world frame; -1: the first pair seen by both
  int max_views = 60;
  std::string output;
};

/// Reads both footages frame by frame, finds the board in each, calibrates the pair and writes the
/// YAML atomically. Throws InputError naming the footage (or the option) on bad input.
void run_calibrate_stereo(const StereoCalibrateArgs& args);

}  // namespace flexid::app
