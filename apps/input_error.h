// The error of bad input: a file, where in it, and what was wrong. apps/main.cc prints it on one
// line and exits with code 2. And the end of a command whose output is written but cannot be
// trusted: apps/main.cc prints its reason on one line and exits with code 3.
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

/// Thrown after every output is written, when the result cannot be trusted (identify/warning.h).
class UntrustedResult : public std::runtime_error {
 public:
  explicit UntrustedResult(const std::string& reason) : std::runtime_error(reason) {}
};

}  // namespace flexid::app
