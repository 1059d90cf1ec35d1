#include "report/footage_facts.h"

#include <stdexcept>

#include "flexid/tracker/footage.h"
#include "report/html_text.h"

namespace flexid::app::report {

FootageFacts footage_facts(const std::string& video, double fps_override) {
  FootageFacts f;
  f.file = video;
  f.fps_override = fps_override > 0 ? fps_override : 0.0;
  if (video.empty()) return f;
  try {
    tracker::FootageOptions o;
    std::unique_ptr<tracker::FootageReader> r;
    try {
      r = tracker::open_footage(video, o);
    } catch (const std::invalid_argument&) {
      o.fps_override = 1.0;  // an image folder without a rate: open it for its size, it claims none
      r = tracker::open_footage(video, o);
      f.fps_file_source = "none";
    }
    const tracker::FootageInfo& info = r->info();
    f.format = info.format;
    f.width = info.width;
    f.height = info.height;
    f.frames = info.frame_count;
    if (o.fps_override == 0.0) {
      f.fps_file = info.fps;
      f.fps_file_source = info.fps_source;
    }
  } catch (const std::exception& e) {
    f.problem = e.what();
  }
  return f;
}

std::string frame_rate_used(const FootageFacts& f) {
  const std::string claim = f.fps_file > 0 ? "the file says " + fmt(f.fps_file, 8) : "the file gives none";
  if (f.fps_override > 0)
    return fmt(f.fps_override, 8) + " frames/s: --fps " + fmt(f.fps_override, 8) + " (" + claim + ")";
  if (f.fps_file > 0)
    return fmt(f.fps_file, 8) + " frames/s: the file's header" +
           (f.fps_file_source.empty() ? "" : " (" + f.fps_file_source + ")");
  return "unknown: the file gives none and no --fps was given";
}

}  // namespace flexid::app::report
