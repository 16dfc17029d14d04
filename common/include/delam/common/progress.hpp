#pragma once
// Progress lines for long work: step, rate, a wall-clock ETA and a residual, at most once per
// interval, and a heartbeat line at least every ~30 s while a long stretch of work runs.
#include <chrono>
#include <cstdint>
#include <string>

namespace delam {

/// "ETA 14:32:05 (in 12 min 3 s)": the local time of day `seconds_left` from now, and the
/// remaining time; "" when seconds_left is not finite or negative.
std::string eta_text(double seconds_left);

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
  /// "step N/TOTAL (P%), ETA ..." toward the planned total (empty when open-ended).
  std::string toward_total(std::int64_t step) const;
  /// Print "label: text" if the interval has passed (or force).
  void message(const std::string& text, bool force = false);
  /// In the middle of long work (e.g. inside a criterion chunk): print "label: step N[/TOTAL],
  /// R steps/s[, ETA], <context>" if `gap_s` seconds passed since the last line.
  void heartbeat(std::int64_t step, const std::string& context = {}, double gap_s = 30.0);
  std::int64_t total() const { return total_; }

 private:
  std::string label_;
  std::int64_t total_;
  double interval_s_;
  bool quiet_;
  std::int64_t first_step_ = -1;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace delam
