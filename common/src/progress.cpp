#include "delam/common/progress.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace delam {
using clock = std::chrono::steady_clock;

Progress::Progress(std::string label, std::int64_t total, double interval_s, bool quiet,
                   std::int64_t first_step)
    : label_(std::move(label)),
      total_(total),
      interval_s_(interval_s),
      quiet_(quiet),
      first_step_(first_step),
      start_(clock::now()),
      last_(start_) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(clock::now() - start_).count();
}

double Progress::rate(std::int64_t step) const {
  const double elapsed = elapsed_s();
  return elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0.0;
}

void Progress::message(const std::string& text, bool force) {
  auto now = clock::now();
  if (quiet_ || (!force && std::chrono::duration<double>(now - last_).count() < interval_s_))
    return;
  last_ = now;
  std::fprintf(stderr, "%s: %s\n", label_.c_str(), text.c_str());
}

void Progress::update(std::int64_t step, double residual, const char* residual_name, bool force) {
  auto now = clock::now();
  if (quiet_ || (!force && std::chrono::duration<double>(now - last_).count() < interval_s_))
    return;
  last_ = now;
  double elapsed = elapsed_s();
  double rate = elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0.0;
  std::string line = fmt::format("{}: step {}", label_, step);
  if (total_ > 0) line += fmt::format("/{}", total_);
  line += fmt::format(", {:.0f} steps/s", rate);
  if (total_ > 0 && rate > 0 && step < total_)
    line += fmt::format(", ETA {:.0f} s", static_cast<double>(total_ - step) / rate);
  if (residual_name) line += fmt::format(", {} {:.3e}", residual_name, residual);
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace delam
