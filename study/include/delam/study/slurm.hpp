#pragma once
// `delam study emit-slurm`: the study as Slurm batch jobs. run-cases.sbatch is an array with one
// task per case (its MPI ranks and CG threads as the task's resources); collect.sbatch, submitted
// with --dependency=afterany on the array, runs the measurements, comparisons and the report.
// submit.sh submits both; re-submitting reruns only the cases whose runs are not complete
// (every task runs `delam study run --resume --case NAME`).
#include <filesystem>
#include <ostream>
#include <string>

#include "delam/study/study.hpp"

namespace delam::study {

struct SlurmOptions {
  std::string partition, account;
  std::string time = "24:00:00";          ///< per array task
  std::string collect_time = "02:00:00";  ///< the collect task
  int np = 1;                             ///< MPI ranks per LAMMPS run
  int threads = 1;                        ///< threads per native CG run
  std::filesystem::path delam;            ///< delam on the cluster (default: this binary)
  std::filesystem::path study_dir;        ///< where the study writes (default: DIR/study)
  /// Launcher of the LAMMPS ranks inside the allocation ("mpirun -np N": OpenMPI reads the
  /// Slurm allocation).
  std::string lmp = "lmp", mpirun = "mpirun";
};

/// Write DIR/run-cases.sbatch, DIR/collect.sbatch and DIR/submit.sh (DIR must not exist or be
/// empty). Returns the array size (the number of cases).
int emit_slurm(const Study& study, const std::filesystem::path& study_file,
               const std::filesystem::path& dir, const SlurmOptions& o, std::ostream& report);

}  // namespace delam::study
