// SIGINT and SIGTERM: every finished output stays (it was renamed into place whole), every
// unfinished one is removed. AtomicFile registers its temporary file here while it is open; the
// handler unlinks the registered ones and ends the process with 128 + the signal (130, 143).
#pragma once

namespace flexid::app {

/// Installs the handlers for SIGINT and SIGTERM, and ignores SIGXFSZ (a file-size limit then fails
/// the write, which AtomicFile reports, instead of killing the process). Called once by main().
void install_interrupt_handlers();

/// The temporary file `path` (kept by the caller until unregister) is removed on a signal.
/// Returns a slot for unregister_temporary, or -1 when every slot is taken (then it is not removed).
int register_temporary(const char* path);
void unregister_temporary(int slot);

}  // namespace flexid::app
