#include "interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace flexid::app {

namespace {

constexpr int kSlots = 64;
constexpr int kPathMax = 4096;

// A slot is written while `used` is false and read by the handler only while it is true; the atomic
// flag (lock-free) orders the two.
struct Slot {
  std::atomic<bool> used{false};
  std::atomic<bool> claimed{false};
  char path[kPathMax];
};
Slot slots[kSlots];
static_assert(std::atomic<bool>::is_always_lock_free, "the handler reads the flags");

void write_stderr(const char* s) {
  const ssize_t ignored = ::write(2, s, std::strlen(s));
  (void)ignored;
}

extern "C" void on_signal(int sig) {
  for (Slot& s : slots)
    if (s.used.load(std::memory_order_acquire)) ::unlink(s.path);
  write_stderr(sig == SIGINT ? "flexid: interrupted (SIGINT): the finished files are kept, the unfinished removed\n"
                             : "flexid: terminated (SIGTERM): the finished files are kept, the unfinished removed\n");
  ::_exit(128 + sig);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGXFSZ, SIG_IGN);
}

int register_temporary(const char* path) {
  if (std::strlen(path) >= static_cast<size_t>(kPathMax)) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (!slots[i].claimed.compare_exchange_strong(expected, true)) continue;
    std::strcpy(slots[i].path, path);
    slots[i].used.store(true, std::memory_order_release);
    return i;
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  slots[slot].used.store(false, std::memory_order_release);
  slots[slot].claimed.store(false, std::memory_order_release);
}

}  // namespace flexid::app
