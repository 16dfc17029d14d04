#pragma once
// Child processes started from an argument vector (never through a shell), with their merged
// stdout/stderr delivered line by line.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace delam {

struct ProcessResult {
  int exit_code = -1;   ///< exit status when the child exited normally, else -1
  int term_signal = 0;  ///< the signal that killed the child, else 0
  bool ok() const { return exit_code == 0 && term_signal == 0; }
  std::string describe() const;  ///< "exit code 1" / "killed by signal 9 (Killed)"
};

struct ProcessOptions {
  std::filesystem::path working_dir;  ///< empty: the caller's
  /// Start the child as the leader of a new process group (pgid = its pid), so that the
  /// caller can later end the child with everything it started (kill(-pid, ...)).
  bool new_process_group = false;
  /// Called with the child's pid right after it started (before any output is read).
  std::function<void(int pid)> on_start;
  /// "NAME=VALUE" entries added to the child's environment (after the caller's, so they win):
  /// e.g. a token that identifies the child later (process_has_environment).
  std::vector<std::string> extra_environment;
};

/// The start time of process `pid` in clock ticks since boot (/proc/PID/stat field 22), or
/// nullopt when there is no such process. With the pid it identifies one process: a pid that is
/// reused belongs to a process with another start time.
std::optional<unsigned long long> process_start_ticks(int pid);

/// Does process `pid`'s initial environment (/proc/PID/environ, readable only for the same
/// user) hold the entry `entry` ("NAME=VALUE") exactly? False when it cannot be read.
bool process_has_environment(int pid, std::string_view entry);

/// Resolve an executable: a name with '/' is checked as a path, otherwise searched on PATH.
std::optional<std::filesystem::path> find_executable(std::string_view name);

/// Run argv[0] with arguments argv[1..]; on_line gets each output line (without '\n').
/// Throws delam::Error when the program cannot be started.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options,
                          const std::function<void(std::string_view)>& on_line);

}  // namespace delam
