// flexid track VIDEO [--calibration CAL.yaml] [--fps F] [-o TRACK.csv]: the target's path, one row
// per frame (interface.md). Exposed so that `flexid run` can call it.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace flexid::app {

struct TrackArgs {
  std::string video;                ///< video file, image folder, or Photron .cih/.mraw
  std::string video2;               ///< camera 2's footage (a stereo pair); empty: one camera
  double target_diameter_m = 0.0;   ///< stereo: > 0 corrects for the oblique image of the target (its outer diameter)
  double target_ring = 0.3;         ///< stereo: ring width / outer radius of that target
  bool target_ring_given = false;   ///< --target-ring was typed (refused where it has no effect)
  std::string calibration;          ///< calibration.yaml; empty: x_m, y_m stay empty
  double fps = 0.0;                 ///< > 0 overrides the footage's frame rate
  std::string output;               ///< TRACK.csv; empty: stdout
  bool partial = false;             ///< on damaged footage, still write the frames before the damage
  std::string method = "target";    ///< "target" (circular target) or "template" (any textured patch)
  std::string polarity = "auto";    ///< "auto", "light" (light disk, the paper's target) or "dark" (dark dot)
  std::vector<std::string> seeds;   ///< "U,V" approximate first-frame centres, one per target
  std::string roi;                  ///< "X,Y,W,H" where detection looks in the first frame
  int targets = 1;                  ///< number of targets (column groups)
  int patch_px = 21;                ///< template patch side for --method template
  double min_quality = 0.7;         ///< below: the frame is reported lost
  bool progress = true;             ///< progress bar on stderr (only when stderr is a terminal)
  bool quiet = false;               ///< no summary on stderr
  /// Called after every frame with (frames done, frames announced or -1) when given (the Python
  /// module's progress).
  std::function<void(long frame, long total)> on_frame;
};

/// TRACK.csv's text and the summary for stderr (`flexid run` keeps the text in memory). Throws
/// InputError (bad footage, calibration or options) naming the file.
struct TrackResult {
  std::string csv;
  std::string summary;
};
TrackResult track_to_csv(const TrackArgs& args);

/// Runs the tracker and writes TRACK.csv atomically. Throws InputError (bad footage, calibration or
/// options) naming the file.
void run_track(const TrackArgs& args);

}  // namespace flexid::app
