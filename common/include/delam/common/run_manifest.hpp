#pragma once
// Every run directory delam writes (coarse runs, exported decks, atomistic setups) carries
// run.json: which model produced it, its scenario (a copy, scenario.toml) and its outputs, so
// that `delam measure DIR` / `delam compare` need nothing else. Format "delam-run", version 1.
#include <filesystem>
#include <map>
#include <string>

namespace delam {

struct RunManifest {
  static constexpr int kVersion = 1;
  /// "coarse" (native), "coarse-lammps" (exported deck), "atomistic-A", "atomistic-B".
  std::string model;
  std::string scenario = "scenario.toml";  ///< relative to the run directory
  /// Named outputs relative to the run directory, e.g. "final_dump" -> "final.dump".
  std::map<std::string, std::string> outputs;
  /// "complete", "generated" (deck not yet run), "running", "failed".
  std::string status = "complete";
  std::string message;  ///< one line: why it failed, or a note
};

/// Write DIR/run.json atomically.
void write_run_manifest(const std::filesystem::path& dir, const RunManifest& manifest);
/// Read DIR/run.json; throws delam::InputError for a missing file, unknown format or version.
RunManifest read_run_manifest(const std::filesystem::path& dir);

}  // namespace delam
