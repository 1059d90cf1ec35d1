// flexid demo [--out DIR]: `flexid run` on the bundled large-release sample, and a summary.
#pragma once

#include <string>

namespace flexid::app {

struct DemoArgs {
  std::string out = "flexid-demo";
  std::string sample = "large_release";
};

/// The bundled videos/ folder: $FLEXID_VIDEOS, else the source tree flexid was built from, else
/// <prefix>/share/flexid/videos beside an installed binary. Empty when none exists.
std::string find_videos_dir();

void run_demo(const DemoArgs& args);

}  // namespace flexid::app
