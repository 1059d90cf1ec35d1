// The footage module's loader: dlopen on first use, at the first of footage_module_paths() that loads.
#include "flexid/tracker/footage_io.h"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <system_error>

#ifndef FLEXID_BINDIR_TO_LIBDIR
#define FLEXID_BINDIR_TO_LIBDIR "../lib"
#endif
#ifndef FLEXID_INSTALL_LIBDIR
#define FLEXID_INSTALL_LIBDIR "/usr/local/lib"
#endif

namespace fs = std::filesystem;

namespace flexid::tracker {

namespace {

std::mutex& codecs_mutex() {
  static std::mutex m;
  return m;
}

const FootageCodecs*& current_codecs() {
  static const FootageCodecs* codecs = nullptr;
  return codecs;
}

using Entry = const FootageCodecs* (*)();

// The module's codecs from `path`; nullptr with `reason` set when it does not load.
const FootageCodecs* load_module(const std::string& path, std::string& reason) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = ::dlerror();
    reason = e ? e : "unknown reason";
    return nullptr;
  }
  // Never closed: the codecs and the libraries behind them stay for the rest of the process.
  void* symbol = ::dlsym(handle, kFootageModuleEntry);
  if (!symbol) {
    const char* e = ::dlerror();
    reason = e ? e : std::string("no symbol ") + kFootageModuleEntry;
    return nullptr;
  }
  const Entry entry = reinterpret_cast<Entry>(symbol);
  const FootageCodecs* codecs = entry();
  if (!codecs) reason = std::string(kFootageModuleEntry) + " returned no codecs";
  return codecs;
}

const FootageCodecs& load_first_module() {
  const std::vector<std::string> paths = footage_module_paths();
  // The reason given: that of the first path where a file exists, else that of the first path.
  std::string named, why;
  bool named_exists = false;
  for (const std::string& path : paths) {
    std::string reason;
    if (const FootageCodecs* codecs = load_module(path, reason)) return *codecs;
    std::error_code ec;
    const bool exists = fs::exists(path, ec);
    if (named.empty() || (exists && !named_exists)) {
      named = path;
      why = reason;
      named_exists = exists;
    }
  }
  std::string also;
  for (const std::string& path : paths)
    if (path != named) also += (also.empty() ? "" : ", ") + path;
  throw FootageModuleError("cannot load the footage module " + named + ": " + why +
                           (also.empty() ? "" : " (also looked at " + also + ")"));
}

}  // namespace

std::vector<std::string> footage_module_paths() {
  std::vector<std::string> paths;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && exe.has_parent_path()) {
    paths.push_back((exe.parent_path() / kFootageModuleName).string());
    paths.push_back((exe.parent_path() / FLEXID_BINDIR_TO_LIBDIR / kFootageModuleName).lexically_normal().string());
  }
  paths.push_back((fs::path(FLEXID_INSTALL_LIBDIR) / kFootageModuleName).lexically_normal().string());
  std::vector<std::string> unique;
  for (const std::string& p : paths)
    if (std::find(unique.begin(), unique.end(), p) == unique.end()) unique.push_back(p);
  return unique;
}

void use_footage_codecs(const FootageCodecs* codecs) {
  std::lock_guard<std::mutex> lock(codecs_mutex());
  current_codecs() = codecs;
}

const FootageCodecs& footage_codecs() {
  std::lock_guard<std::mutex> lock(codecs_mutex());
  if (!current_codecs()) current_codecs() = &load_first_module();
  return *current_codecs();
}

}  // namespace flexid::tracker
