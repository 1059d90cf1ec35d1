// The error of bad input: a file, where in it, and what was wrong. apps/main.cc prints it on one
// line and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace flexid::app {

class InputError : public std::runtime_error {
 public:
  /// file: the path as the user gave it; line: 1-based, or 0 when not known.
  InputError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(format(file, line, what)) {}
  InputError(const std::string& file, const std::string& what) : InputError(file, 0, what) {}

 private:
  static std::string format(const std::string& file, int line, const std::string& what) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + what;
  }
};

}  // namespace flexid::app
