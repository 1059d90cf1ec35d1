#include "atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "input_error.h"
#include "interrupt.h"

namespace flexid::app {

AtomicFile::AtomicFile(std::string path, std::ios::openmode mode)
    : path_(std::move(path)), tmp_(path_ + ".tmp-" + std::to_string(::getpid())) {
  slot_ = register_temporary(tmp_.c_str());  // before the file exists: a signal never leaves it
  out_.open(tmp_, mode | std::ios::out | std::ios::trunc);
  if (!out_) {
    unregister_temporary(slot_);
    throw InputError(path_, "cannot write here (does the folder exist?)");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  unregister_temporary(slot_);
}

void AtomicFile::commit() {
  errno = 0;
  out_.flush();
  bool good = static_cast<bool>(out_);
  const int flush_errno = errno;
  out_.close();
  good = good && !out_.fail();
  if (!good) {
    const int e = flush_errno ? flush_errno : errno;
    const bool known = e == ENOSPC || e == EFBIG || e == EDQUOT || e == EIO;
    throw InputError(path_, std::string("write failed: ") + (known ? std::strerror(e) : "disk full or a file-size limit?") +
                                "; nothing was written");
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw InputError(path_, "cannot move the finished file into place: " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicFile f(path, std::ios::binary);
  f.stream() << contents;
  f.commit();
}

}  // namespace flexid::app
