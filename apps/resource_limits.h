// What the machine can do, checked before a count or size a user gave turns into an allocation: an
// estimate of the memory a command will need against a budget, refused with InputError naming the
// file or option and both figures.
#pragma once

#include <cstdint>
#include <string>

namespace flexid::app {

/// The memory one command may plan to use [bytes]: FLEXID_MEMORY_LIMIT_MB when set (a positive whole
/// number of MiB), else half the physical memory (sysconf), lowered to the address-space limit
/// (RLIMIT_AS) when one is set.
std::uint64_t memory_budget_bytes();

/// The budget's text for messages, e.g. "11.6 GiB (half this machine's memory)".
std::string memory_budget_text();

/// Throws InputError(where, line, what + " needs about N of memory, more than ...") when `bytes`
/// (an estimate; NaN or infinite counts as too much) exceeds memory_budget_bytes().
void require_memory(const std::string& where, int line, double bytes, const std::string& what);

/// Bytes per simulated step a simulation keeps (the marker's time, position and velocity in double
/// and in the fit's ceres::Jet<double, 4>, the output row, and the shapes the report draws): a
/// generous bound for both structures.
inline constexpr double kBytesPerSimulatedStep = 512.0;

}  // namespace flexid::app
