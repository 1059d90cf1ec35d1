// For the harnesses: the fuzzer's bytes as a file a reader opens by name, and the errors a reader
// may end in (its message for a user). Anything else escaping a reader is a finding: the harness
// aborts, and libFuzzer keeps the input.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "input_error.h"

namespace flexid::fuzz {

/// A folder of this process under the system's temporary one, made once.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    // tmpfs when there is one: a file system that flushes a truncated file on close (ext4) makes
    // every execution wait for the disk.
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    const auto d = base / ("flexid_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// `size` bytes at `data` written to scratch()/name; its path.
inline std::string write_file(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = (scratch() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `read`; an InputError or std::invalid_argument (the readers' refusals) is expected, any
/// other exception aborts with its message.
template <class Read>
void expect_refusal_or_success(Read read) {
  try {
    read();
  } catch (const app::InputError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "a reader let through %s\n", e.what());
    std::abort();
  }
}

}  // namespace flexid::fuzz
