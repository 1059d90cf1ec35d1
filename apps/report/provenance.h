// Where a report came from: flexid's version, the command that wrote it, and the `flexid run`
// command that reproduces it.
#pragma once

#include <string>

namespace flexid::app::report {

/// CMake's PROJECT_VERSION of this build, e.g. "0.1.0".
std::string flexid_version();

/// A word for a POSIX shell: unchanged when it holds only safe characters, else in single quotes.
std::string shell_quote(const std::string& word);

/// This process's command line as typed (Linux's /proc/self/cmdline, each word shell-quoted), the
/// program named by its file name; empty when it cannot be read.
std::string process_command_line();

/// `flexid run VIDEO [VIDEO2] --experiment EXP --calibration CAL [--fps F] [OPTIONS] --out DIR`
/// (`options`: further options as typed, e.g. " --target-diameter-m 0.02"); empty when the video,
/// experiment or calibration is not known.
std::string run_command(const std::string& video, const std::string& experiment, const std::string& calibration,
                        double fps, const std::string& out, const std::string& video2 = "", const std::string& options = "");

}  // namespace flexid::app::report
