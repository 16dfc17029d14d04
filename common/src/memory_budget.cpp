#include "delam/common/memory_budget.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"

namespace delam {

std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::uint64_t memory_budget_bytes() {
  const std::uint64_t physical = physical_memory_bytes();
  std::uint64_t budget =
      physical > 0
          ? static_cast<std::uint64_t>(kMemoryBudgetFraction * static_cast<double>(physical))
          : std::uint64_t{16} << 30;
  if (const char* env = std::getenv("DELAM_MEMORY_LIMIT_BYTES"); env && *env) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(env, &end, 10);
    if (end && *end == '\0' && v > 0 && v < budget) budget = v;
  }
  return budget;
}

void check_memory_estimate(std::string_view key, std::string_view value, double bytes,
                           std::string_view how) {
  const std::uint64_t budget = memory_budget_bytes();
  if (std::isfinite(bytes) && bytes <= static_cast<double>(budget)) return;
  const std::uint64_t physical = physical_memory_bytes();
  throw Error(fmt::format(
      "{} = {}: needs about {} ({}), more than the {} delam may use on this machine ({}); "
      "refused before allocating",
      key, value, std::isfinite(bytes) ? format_bytes(bytes) : std::string("an unbounded amount"),
      how, format_bytes(static_cast<double>(budget)),
      physical > 0 ? fmt::format("{:.0f}% of its {}", 100 * kMemoryBudgetFraction,
                                 format_bytes(static_cast<double>(physical)))
                   : std::string("its memory is unknown")));
}

}  // namespace delam
