// flexid demo [--out DIR] [--plate [--stereo]]: `flexid run` on a bundled sample, and a summary
// against its truth.
#pragma once

#include <string>

namespace flexid::app {

struct DemoArgs {
  std::string out = "flexid-demo";
  std::string sample = "large_release";
  bool plate = false;  ///< the plate sample (videos/plate) instead of `sample`
  bool stereo = false;  ///< with plate: the stereo plate sample (videos/plate_stereo, two cameras)
  std::string uncertainty;  ///< the fit's --uncertainty (full or quick)
};

/// The bundled videos/ folder: $FLEXID_VIDEOS, else the source tree flexid was built from, else
/// <prefix>/share/flexid/videos beside an installed binary. Empty when none exists.
std::string find_videos_dir();

void run_demo(const DemoArgs& args);

}  // namespace flexid::app
