// Output files that appear whole or not at all: written beside their destination under a temporary
// name and renamed into place by commit(). The temporary is removed on SIGINT/SIGTERM too
// (apps/interrupt.h).
#pragma once

#include <fstream>
#include <string>

namespace flexid::app {

class AtomicFile {
 public:
  /// Opens "<path>.tmp-<pid>" for writing; throws InputError when it cannot.
  explicit AtomicFile(std::string path, std::ios::openmode mode = std::ios::out);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  std::ofstream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& temporary_path() const { return tmp_; }
  /// Flushes, closes and renames onto the destination; throws InputError on failure (a full disk, a
  /// file-size limit: "write failed: No space left on device"), the temporary then removed.
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
  int slot_ = -1;  // interrupt.h's registration of tmp_
};

/// Writes `contents` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace flexid::app
