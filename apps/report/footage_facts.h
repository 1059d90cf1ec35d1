// The footage as the report states it: its reader's header (size, frames, rate) and which frame
// rate the track used and why.
#pragma once

#include <string>

#include "report/report.h"

namespace flexid::app::report {

/// Opens `video` (its header only: no frame is decoded) and notes what it says; `fps_override` > 0
/// is the --fps that replaced its rate. Never throws: a footage that cannot be opened is `problem`.
FootageFacts footage_facts(const std::string& video, double fps_override);

/// "500 frames/s: --fps 500 (the file says 30)", "30 frames/s: the file's header (container)", ...
std::string frame_rate_used(const FootageFacts& f);

}  // namespace flexid::app::report
