#pragma once
// `delam study run`: every step of every case as a child process of the delam binary itself
// (and lmp for exported CG decks), on a local job pool that shares the cores between CG threads
// and LAMMPS ranks. DIR/manifest.json (format "delam-study", version 1) records per case and
// per step its status, wall time and provenance; --resume reruns only what had not completed.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "delam/study/study.hpp"

namespace delam::study {

inline constexpr int kManifestVersion = 1;

struct RunOptions {
  int jobs = 0;     ///< steps running at once; 0: the number of cores
  int cores = 0;    ///< cores to share; 0: hardware_concurrency()
  int np = 1;       ///< MPI ranks of every LAMMPS run
  int threads = 1;  ///< threads of every native CG run
  bool resume = false;
  bool quiet = false;
  std::filesystem::path delam;  ///< the delam binary the steps run (default: this process')
  std::string lmp = "lmp", mpirun = "mpirun";
  std::vector<std::string> command_line;  ///< of this invocation, for the manifest
  /// Run only the steps of these cases (Slurm array tasks); empty: every case.
  std::vector<std::string> only_cases;
  bool comparisons_only = false;  ///< run only the comparisons (the Slurm collect task)
  bool plan_only = false;         ///< write the study directory and manifest, run nothing
};

struct RunSummary {
  int cases = 0, cases_complete = 0, cases_failed = 0;
  int comparisons = 0, passed = 0, failed = 0, not_run = 0;
  int required_failed = 0;  ///< required comparisons that failed or could not run
  int steps_run = 0, steps_reused = 0;
};

/// Run (or resume) the study into `dir`. Refuses before any work: a non-empty `dir` without
/// --resume, --resume without a manifest, a study or input changed since the first run (naming
/// what changed), a missing lmp/mpirun when a model needs LAMMPS. A failing step is recorded with
/// its reason and the study goes on; the steps after it are skipped.
RunSummary run_study(const Study& study, const std::filesystem::path& dir, const RunOptions& o,
                     std::ostream& report);

/// SHA-256 of a file's bytes, lowercase hex. Throws delam::Error when it cannot be read.
std::string sha256_file(const std::filesystem::path& file);
/// SHA-256 of a byte string, lowercase hex.
std::string sha256_text(std::string_view bytes);

/// The path of the running executable (/proc/self/exe).
std::filesystem::path self_executable();

}  // namespace delam::study
