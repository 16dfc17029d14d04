#pragma once
// Progress lines for long work: step, rate, ETA and a residual, at most once per interval.
#include <chrono>
#include <cstdint>
#include <string>

namespace delam {

class Progress {
 public:
  /// label: what is running; total: planned steps (0 = open-ended); interval_s: minimum gap
  /// between lines. Lines go to stderr unless quiet.
  Progress(std::string label, std::int64_t total, double interval_s = 2.0, bool quiet = false,
           std::int64_t first_step = 0);

  /// Report that `step` steps are done; `residual` is printed with `residual_name` if not empty.
  void update(std::int64_t step, double residual = 0.0, const char* residual_name = nullptr,
              bool force = false);
  double elapsed_s() const;
  /// Steps per second since the start.
  double rate(std::int64_t step) const;
  /// Print "label: text" if the interval has passed (or force).
  void message(const std::string& text, bool force = false);

 private:
  std::string label_;
  std::int64_t total_;
  double interval_s_;
  bool quiet_;
  std::int64_t first_step_ = -1;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace delam
