#include "report/provenance.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#ifndef FLEXID_VERSION
#error "FLEXID_VERSION is defined by apps/CMakeLists.txt (PROJECT_VERSION)"
#endif

namespace flexid::app::report {

std::string flexid_version() { return FLEXID_VERSION; }

std::string shell_quote(const std::string& w) {
  bool safe = !w.empty();
  for (char c : w)
    safe = safe && (std::isalnum(static_cast<unsigned char>(c)) || std::string("_./=:,+-@%").find(c) != std::string::npos);
  if (safe) return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string process_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string line, word;
  bool first = true;
  for (char c : raw) {
    if (c != '\0') {
      word += c;
      continue;
    }
    if (first) word = std::filesystem::path(word).filename().string();
    line += (first ? "" : " ") + shell_quote(word);
    word.clear();
    first = false;
  }
  return line;
}

std::string run_command(const std::string& video, const std::string& experiment, const std::string& calibration,
                        double fps, const std::string& out, const std::string& video2, const std::string& options) {
  if (video.empty() || experiment.empty() || calibration.empty()) return "";
  std::ostringstream c;
  c << "flexid run " << shell_quote(video) << (video2.empty() ? "" : " " + shell_quote(video2)) << " --experiment "
    << shell_quote(experiment) << " --calibration " << shell_quote(calibration);
  if (fps > 0) c << " --fps " << fps;
  c << options;
  c << " --out " << shell_quote(out.empty() ? "DIR" : out);
  return c.str();
}

}  // namespace flexid::app::report
