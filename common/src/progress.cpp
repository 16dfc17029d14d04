#include "delam/common/progress.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <ctime>

namespace delam {
using clock = std::chrono::steady_clock;

std::string eta_text(double seconds_left) {
  if (!std::isfinite(seconds_left) || seconds_left < 0 || seconds_left > 1e9) return {};
  const std::time_t at = std::time(nullptr) + static_cast<std::time_t>(std::lround(seconds_left));
  std::tm local{};
  localtime_r(&at, &local);
  char clock_text[32];
  std::strftime(clock_text, sizeof clock_text,
                seconds_left < 86400 ? "%H:%M:%S" : "%Y-%m-%d %H:%M:%S", &local);
  const auto s = static_cast<std::int64_t>(std::lround(seconds_left));
  std::string left;
  if (s < 60)
    left = fmt::format("{} s", s);
  else if (s < 3600)
    left = fmt::format("{} min {} s", s / 60, s % 60);
  else
    left = fmt::format("{} h {:02d} min", s / 3600, (s % 3600) / 60);
  return fmt::format("ETA {} (in {})", clock_text, left);
}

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

std::string Progress::toward_total(std::int64_t step) const {
  if (total_ <= 0) return {};
  std::string text = fmt::format("step {}/{} ({:.1f}%)", step, total_,
                                 100.0 * static_cast<double>(step) / static_cast<double>(total_));
  const double r = rate(step);
  if (r > 0 && step < total_) {
    const std::string eta = eta_text(static_cast<double>(total_ - step) / r);
    if (!eta.empty()) text += ", " + eta;
  }
  return text;
}

void Progress::message(const std::string& text, bool force) {
  auto now = clock::now();
  if (quiet_ || (!force && std::chrono::duration<double>(now - last_).count() < interval_s_))
    return;
  last_ = now;
  std::fprintf(stderr, "%s: %s\n", label_.c_str(), text.c_str());
}

void Progress::heartbeat(std::int64_t step, const std::string& context, double gap_s) {
  const auto now = clock::now();
  if (quiet_ || std::chrono::duration<double>(now - last_).count() < gap_s) return;
  last_ = now;
  std::string line = total_ > 0 ? toward_total(step) : fmt::format("step {}", step);
  line += fmt::format(", {:.0f} steps/s", rate(step));
  if (!context.empty()) line += ", " + context;
  std::fprintf(stderr, "%s: %s\n", label_.c_str(), line.c_str());
}

void Progress::update(std::int64_t step, double residual, const char* residual_name, bool force) {
  auto now = clock::now();
  if (quiet_ || (!force && std::chrono::duration<double>(now - last_).count() < interval_s_))
    return;
  last_ = now;
  std::string line = fmt::format("{}: ", label_);
  line += total_ > 0 ? toward_total(step) : fmt::format("step {}", step);
  line += fmt::format(", {:.0f} steps/s", rate(step));
  if (residual_name) line += fmt::format(", {} {:.3e}", residual_name, residual);
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace delam
