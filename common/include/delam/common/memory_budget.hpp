#pragma once
// Work whose memory grows with an input number (grid points, lattice sites, slice samples, cases)
// is estimated before anything is allocated and refused with the numbers when it cannot fit,
// instead of allocating until std::bad_alloc or the kernel's OOM killer ends the process.
#include <cstdint>
#include <string_view>

namespace delam {

/// Fraction of this machine's physical memory one delam command may plan to use.
inline constexpr double kMemoryBudgetFraction = 0.8;

/// Physical memory of this machine in bytes (sysconf), 0 when unknown.
std::uint64_t physical_memory_bytes();

/// The bytes one command may plan to use: kMemoryBudgetFraction x physical memory (16 GiB when
/// unknown); $DELAM_MEMORY_LIMIT_BYTES, when set to a positive integer, lowers it.
std::uint64_t memory_budget_bytes();

/// Throws delam::Error "KEY = VALUE: needs about B (HOW), more than the M delam may use on this
/// machine (80% of its P)" when `bytes` (an estimate, may be inf/NaN: refused too) exceeds
/// memory_budget_bytes(). `key`/`value` name the input that sets the size.
void check_memory_estimate(std::string_view key, std::string_view value, double bytes,
                           std::string_view how);

}  // namespace delam
