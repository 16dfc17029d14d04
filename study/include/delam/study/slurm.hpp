#pragma once
// `delam study emit-slurm`: the study as Slurm batch jobs. run-cases.sbatch is an array with one
// task per case (its MPI ranks and CG threads as the task's resources); collect.sbatch, submitted
// with --dependency=afterany on the array(s), runs the comparisons and the report. submit.sh
// submits both (one array per distinct time limit, see --time-for); re-submitting reruns only the
// cases whose runs are not complete (every task runs `delam study run --resume --case NAME`).
// Every submission is recorded in STUDY_DIR/slurm/jobs.tsv, and each task's Slurm output is
// STUDY_DIR/slurm/case-<array job>_<index>.out: `delam study status` reads both.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "delam/common/slurm_syntax.hpp"
#include "delam/study/study.hpp"

namespace delam::study {

struct SlurmOptions {
  std::string partition, account, qos;  ///< #SBATCH --partition / --account / --qos (optional)
  std::string time = "24:00:00";        ///< --time of a case task (Slurm's time syntax)
  std::map<std::string, std::string> model_time;  ///< --time-for MODEL=TIME: a case's limit is
                                                  ///< the longest of its models' (else `time`)
  std::string collect_time = "02:00:00";          ///< the collect task's --time
  std::string mem;                   ///< --mem per node of a case task, e.g. "4G" (optional)
  int np = 1;                        ///< MPI ranks per LAMMPS run (the task's --ntasks)
  int threads = 1;                   ///< threads per native CG run (--cpus-per-task)
  std::vector<std::string> modules;  ///< `module load NAME` before each task
  std::filesystem::path env_file;    ///< a file each task sources (optional)
  std::filesystem::path delam;       ///< delam on the cluster (default: this binary)
  std::filesystem::path study_dir;   ///< where the study writes (default: DIR/study)
  /// LAMMPS and the launcher of its ranks inside the allocation ("mpirun -np N": Open MPI reads
  /// the Slurm allocation; N is the task's $SLURM_NTASKS).
  std::string lmp = "lmp", mpirun = "mpirun";
};

/// A value that cannot go into a batch script: what() is "KEY = VALUE: why" (a usage error).
using SlurmOptionError = delam::SlurmValueError;
using delam::slurm_time_seconds;

/// Limits of the values emit-slurm accepts (documented in docs/slurm.md).
inline constexpr int kMaxSlurmThreads = 1024;  ///< --cpus-per-task of one task
inline constexpr int kMaxSlurmRanks = 65536;   ///< --ntasks of one task

/// Check every option against Slurm's and bash's syntax before anything is written: names
/// (partition, account, QOS, modules) of letters, digits and - _ . (and / + for modules), the
/// times, --mem as a number with an optional K/M/G/T suffix, thread and rank counts within the
/// limits above, paths without control characters, the environment file readable, each
/// --time-for model one the study runs. Throws SlurmOptionError.
void check_slurm_options(const Study& study, const SlurmOptions& o);

/// Write DIR/run-cases.sbatch, DIR/collect.sbatch and DIR/submit.sh (DIR must not exist or be
/// empty). Returns the array size (the number of cases).
int emit_slurm(const Study& study, const std::filesystem::path& study_file,
               const std::filesystem::path& dir, const SlurmOptions& o, std::ostream& report);

/// The scheduler's view of a study's cases, index by case: "" (never submitted) or e.g.
/// "PENDING (job 12_3)", "RUNNING (job 12_3)", "TIMEOUT (job 12_3)", "CANCELLED (job 12_3)".
/// From STUDY_DIR/slurm/jobs.tsv (the submissions), squeue when it is on PATH (Slurm keeps a
/// finished job for MinJobAge only; sacct needs slurmdbd, so it is not used), and otherwise the
/// "CANCELLED ... DUE TO TIME LIMIT" line slurmstepd writes to the task's output file.
std::vector<std::string> scheduler_states(const std::filesystem::path& study_dir,
                                          std::size_t cases);

}  // namespace delam::study
