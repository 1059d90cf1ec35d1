#include "resource_limits.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "input_error.h"

namespace flexid::app {

namespace {

std::string bytes_text(double b) {
  char s[64];
  if (!std::isfinite(b) || b > 1e18) return "more than 1 EiB";
  if (b >= 1024.0 * 1024 * 1024) std::snprintf(s, sizeof s, "%.1f GiB", b / (1024.0 * 1024 * 1024));
  else std::snprintf(s, sizeof s, "%.0f MiB", std::ceil(b / (1024.0 * 1024)));
  return s;
}

// FLEXID_MEMORY_LIMIT_MB as bytes; 0 when unset or not a positive whole number.
std::uint64_t limit_from_environment() {
  const char* v = std::getenv("FLEXID_MEMORY_LIMIT_MB");
  if (!v || !*v) return 0;
  char* end = nullptr;
  const unsigned long long mb = std::strtoull(v, &end, 10);
  if (*end || mb == 0 || mb > (1ull << 40)) return 0;
  return mb * 1024ull * 1024ull;
}

}  // namespace

std::uint64_t memory_budget_bytes() {
  if (const std::uint64_t env = limit_from_environment()) return env;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  std::uint64_t budget = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2
                                               : (4ull << 30);  // unknown: 4 GiB
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY && as.rlim_cur / 2 < budget) budget = as.rlim_cur / 2;
  return budget;
}

std::string memory_budget_text() {
  return bytes_text(static_cast<double>(memory_budget_bytes())) +
         (limit_from_environment() ? " (FLEXID_MEMORY_LIMIT_MB)" : " (half this machine's memory)");
}

void require_memory(const std::string& where, int line, double bytes, const std::string& what) {
  if (bytes <= static_cast<double>(memory_budget_bytes())) return;
  throw InputError(where, line, what + " needs about " + bytes_text(bytes) + " of memory, more than the " + memory_budget_text() +
                                    " a command may use");
}

}  // namespace flexid::app
