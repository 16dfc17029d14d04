#pragma once
// Reading the output of an atomistic deck while it runs: protocol stage, step, the criteria's
// values, and every sign of failure (ERROR / lost atoms lines, mpirun refusing, no "Total wall
// time"). Lines come from LAMMPS' merged stdout/stderr, one at a time.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace delam::atomistic {

class RunMonitor {
 public:
  /// progress: called with a ready progress line (at most every interval_s, and at stage changes).
  explicit RunMonitor(std::function<void(const std::string&)> progress = {},
                      double interval_s = 2.0);

  void line(std::string_view text);

  int stage() const { return stage_; }  ///< 0 before "delam-stage 1"
  std::int64_t step() const { return step_; }
  const std::optional<std::string>& error() const { return error_; }  ///< first failure line
  bool finished() const { return total_wall_time_; }                  ///< saw "Total wall time"
  bool complete() const { return complete_; }                         ///< saw "delam-complete"

  // results, from the deck's delam-* lines
  bool contact_reached = false, relax_met = false;
  std::int64_t contact_step = -1, relax_step = -1, final_step = -1, away_atoms = 0;
  double contacted = 0, max_displacement = 0, drift = 0, e_substrate = 0, potential_energy = 0;
  double minimized_energy_per_atom = 0, minimized_lx = 0, minimized_ly = 0;

  /// "stage 3/4 (contact): step 2400, 131 steps/s, contacted 0.620 -> 0.900, ETA ~40 s".
  std::string describe() const;

 private:
  void stage_changed(int stage, std::string name);
  void emit(bool force);

  std::function<void(const std::string&)> progress_;
  double interval_s_;
  int stage_ = 0;
  std::string stage_name_;
  std::int64_t step_ = 0, stage_first_step_ = 0;
  std::chrono::steady_clock::time_point stage_start_, last_emit_;
  std::optional<std::string> error_;
  bool total_wall_time_ = false, complete_ = false;
  double target_ = 0;  ///< contact_fraction / motion_tolerance, when known
  // last two criterion samples (step, value) for the ETA
  std::int64_t prev_step_ = -1, cur_step_ = -1;
  double prev_value_ = 0, cur_value_ = 0;
  std::chrono::steady_clock::time_point prev_time_, cur_time_;

 public:
  /// Targets used for the ETA (from the scenario): contact fraction, motion tolerance.
  double contact_target = 0.9, motion_target = 0.01;
};

}  // namespace delam::atomistic
