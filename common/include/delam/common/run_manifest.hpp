#pragma once
// Every run directory delam writes (coarse runs, exported decks, atomistic setups) carries
// run.json: which model produced it, its scenario (a copy, scenario.toml) and its outputs, so
// that `delam measure DIR` / `delam compare` need nothing else. Format "delam-run", version 1.
#include <exception>
#include <filesystem>
#include <map>
#include <string>

#include "delam/common/error.hpp"

namespace delam {

struct RunManifest {
  static constexpr int kVersion = 1;
  /// "coarse" (native), "coarse-lammps" (exported deck), "atomistic-A", "atomistic-B".
  std::string model;
  std::string scenario = "scenario.toml";  ///< relative to the run directory
  /// Named outputs relative to the run directory, e.g. "final_dump" -> "final.dump".
  std::map<std::string, std::string> outputs;
  /// "complete", "generated" (deck not yet run), "running", "failed", "snapshot" (a frame of an
  /// unfinished run, `delam coarse snapshot`; message says which).
  std::string status = "complete";
  std::string message;  ///< one line: why it failed, or a note
  /// Where the run's start state came from, when not its scenario's own start (coarse runs
  /// `--from RUN`: "start", "from_run", ...); written as "provenance" only when not empty.
  std::map<std::string, std::string> provenance;
};

/// Write DIR/run.json atomically.
void write_run_manifest(const std::filesystem::path& dir, const RunManifest& manifest);
/// Write DIR/run.json as `manifest` with status "failed" and message `reason`. Never throws: the
/// caller is already failing (a run.json that cannot be written is left as it was).
void mark_run_failed(const std::filesystem::path& dir, RunManifest manifest,
                     const std::string& reason) noexcept;

/// Run `work()`, the part of a command during which DIR/run.json says "running". If it throws
/// anything (delam::Error, std::bad_alloc, ...), run.json becomes "failed" with the reason
/// (failure_reason) and the exception propagates: a run that dies always says so.
template <class Work>
void run_with_failure_status(const std::filesystem::path& dir, const RunManifest& manifest,
                             Work&& work) {
  try {
    work();
  } catch (...) {
    mark_run_failed(dir, manifest, failure_reason(std::current_exception()));
    throw;
  }
}

/// While alive, SIGINT, SIGTERM and SIGHUP leave DIR/run.json as `interrupted` with status
/// "failed" before the process dies of the same signal: that manifest is written beforehand to
/// DIR/.delam-interrupted/ and the handler only renames it into place (rename is
/// async-signal-safe). One guard at a time; destroy it before DIR is moved.
class InterruptedRunGuard {
 public:
  InterruptedRunGuard(const std::filesystem::path& dir, RunManifest interrupted);
  ~InterruptedRunGuard();
  InterruptedRunGuard(const InterruptedRunGuard&) = delete;
  InterruptedRunGuard& operator=(const InterruptedRunGuard&) = delete;

 private:
  std::filesystem::path side_;
};

/// Read DIR/run.json; throws delam::InputError for a missing file, unknown format or version, and
/// for a "scenario" or "outputs" path that leaves DIR (confined_path: absolute, "..", a symlink
/// out).
RunManifest read_run_manifest(const std::filesystem::path& dir);

}  // namespace delam
