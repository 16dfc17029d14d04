#include "delam/atomistic/run_monitor.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "delam/common/error.hpp"

namespace delam::atomistic {
namespace {
using clock = std::chrono::steady_clock;

std::vector<std::string> words(std::string_view text) {
  std::istringstream in{std::string(text)};
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// Value after `key` in "k1 v1 k2 v2 ..." word lists.
template <class T>
bool value_after(const std::vector<std::string>& w, std::string_view key, T& out) {
  for (std::size_t i = 0; i + 1 < w.size(); ++i)
    if (w[i] == key) {
      try {
        if constexpr (std::is_same_v<T, double>)
          out = std::stod(w[i + 1]);
        else
          out = static_cast<T>(std::stoll(w[i + 1]));
        return true;
      } catch (const std::exception&) {
        return false;
      }
    }
  return false;
}

bool is_integer(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

}  // namespace

RunMonitor::RunMonitor(std::function<void(const std::string&)> progress, double interval_s)
    : progress_(std::move(progress)),
      interval_s_(interval_s),
      stage_start_(clock::now()),
      last_emit_(stage_start_) {}

void RunMonitor::stage_changed(int stage, std::string name) {
  stage_ = stage;
  stage_name_ = std::move(name);
  stage_first_step_ = step_;
  stage_start_ = clock::now();
  prev_step_ = cur_step_ = -1;
  emit(true);
}

void RunMonitor::line(std::string_view text) {
  const auto w = words(text);
  if (w.empty()) return;
  const std::string& head = w[0];
  if (!error_) {
    if (head.rfind("ERROR", 0) == 0)
      error_ = one_line(text);
    else if (text.find("Lost atoms") != std::string_view::npos)
      error_ = one_line(text);
    else if (text.find("mpirun has detected an attempt to run as root") != std::string_view::npos)
      error_ =
          "mpirun refuses to run as root: set OMPI_ALLOW_RUN_AS_ROOT=1 and "
          "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
          "(or run as a normal user)";
    else if (text.find("was not able to launch") != std::string_view::npos ||
             text.find("There are not enough slots available") != std::string_view::npos)
      error_ = fmt::format("mpirun could not start the ranks: {}", one_line(text));
  }
  if (head == "Total" && w.size() > 2 && w[1] == "wall" && w[2] == "time:") total_wall_time_ = true;
  if (head == "delam-complete") complete_ = true;
  if (head == "delam-stage" && w.size() >= 3) {
    try {
      stage_changed(std::stoi(w[1]), w[2]);
    } catch (const std::exception&) {
    }
    return;
  }
  if (head == "delam-minimized") {
    value_after(w, "sheet_energy_per_atom", minimized_energy_per_atom);
    value_after(w, "lx", minimized_lx);
    value_after(w, "ly", minimized_ly);
    return;
  }
  if (head == "delam-check" && w.size() >= 4) {
    value_after(w, "step", step_);
    double v = 0;
    const bool relax = w[1] == "relax";
    if (value_after(w, relax ? "max_displacement" : "contacted", v)) {
      prev_step_ = cur_step_;
      prev_value_ = cur_value_;
      prev_time_ = cur_time_;
      cur_step_ = step_;
      cur_value_ = v;
      cur_time_ = clock::now();
      target_ = relax ? motion_target : contact_target;
    }
    emit(false);
    return;
  }
  if (head == "delam-contact" && w.size() >= 2) {
    contact_reached = w[1] == "reached";
    value_after(w, "step", contact_step);
    value_after(w, "contacted", contacted);
    return;
  }
  if (head == "delam-relax" && w.size() >= 2) {
    relax_met = w[1] == "met";
    value_after(w, "step", relax_step);
    value_after(w, "max_displacement", max_displacement);
    value_after(w, "drift", drift);
    return;
  }
  if (head == "delam-final") {
    value_after(w, "step", final_step);
    value_after(w, "contacted", contacted);
    value_after(w, "away_atoms", away_atoms);
    value_after(w, "e_substrate", e_substrate);
    value_after(w, "pe", potential_energy);
    return;
  }
  // thermo lines: an integer step first, then numbers
  if (stage_ > 0 && is_integer(head) && w.size() >= 2) {
    try {
      std::stod(w[1]);
      step_ = std::stoll(head);
      emit(false);
    } catch (const std::exception&) {
    }
  }
}

std::string RunMonitor::describe() const {
  const double elapsed = std::chrono::duration<double>(clock::now() - stage_start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(step_ - stage_first_step_) / elapsed : 0.0;
  std::string text =
      fmt::format("atomistic run: stage {}/4 ({}): step {}", stage_, stage_name_, step_);
  if (stage_ > 1 && step_ > stage_first_step_) text += fmt::format(", {:.0f} steps/s", rate);
  if (cur_step_ >= 0 && (stage_ == 3 || stage_ == 4)) {
    const bool relax = stage_ == 4;
    text += fmt::format(", {} {:.4g} (target {} {:.4g})", relax ? "max displacement" : "contacted",
                        cur_value_, relax ? "<" : ">=", target_);
    if (prev_step_ >= 0 && cur_step_ > prev_step_) {
      const double dt = std::chrono::duration<double>(cur_time_ - prev_time_).count();
      double remaining = -1;
      if (relax && cur_value_ > 0 && prev_value_ > cur_value_ && target_ > 0) {
        // displacement decays roughly exponentially: extrapolate log(value)
        const double per_s = std::log(prev_value_ / cur_value_) / dt;
        remaining = std::log(cur_value_ / target_) / per_s;
      } else if (!relax && cur_value_ > prev_value_) {
        remaining = (target_ - cur_value_) / ((cur_value_ - prev_value_) / dt);
      }
      if (remaining > 0 && std::isfinite(remaining))
        text += fmt::format(", ETA ~{:.0f} s", remaining);
    }
  }
  return text;
}

void RunMonitor::emit(bool force) {
  if (!progress_) return;
  const auto now = clock::now();
  if (!force && std::chrono::duration<double>(now - last_emit_).count() < interval_s_) return;
  last_emit_ = now;
  progress_(describe());
}

}  // namespace delam::atomistic
