#pragma once
// The work behind `delam atomistic ...`; the CLI only parses arguments and calls these.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "delam/scenario/scenario.hpp"

namespace delam::atomistic {

struct GenerateOptions {
  /// Directory with CH.airebo and SiC.tersoff; empty: $LAMMPS_POTENTIALS, else
  /// /usr/share/lammps/potentials.
  std::filesystem::path potentials;
};

struct GenerateReport {
  std::int64_t atoms = 0, sheet_atoms = 0, substrate_atoms = 0;
  double seconds = 0;  ///< wall time of building and writing everything
};

/// `delam atomistic generate`: the complete LAMMPS setup of the scenario in `dir` (created as
/// dir.partial, renamed when complete): start.data, system.lmp, substrate.lmp, in.atomistic.lmp,
/// CH.airebo (copied), SiC_CSi.tersoff (model B, derived), setup.json, scenario.toml and run.json
/// (model "atomistic-A"/"atomistic-B", status "generated").
GenerateReport generate(const scenario::Scenario& s, const std::filesystem::path& dir,
                        const GenerateOptions& options, std::ostream& report);

/// The potential directory `generate` uses (see GenerateOptions::potentials).
std::filesystem::path potential_directory(const std::filesystem::path& requested);

struct RunOptions {
  int np = 1;                     ///< MPI ranks; > 1 runs `mpirun -np N lmp ...`
  std::string lmp = "lmp";        ///< LAMMPS executable (name on PATH or path)
  std::string mpirun = "mpirun";  ///< MPI launcher for np > 1
  std::vector<std::pair<std::string, std::string>> vars;  ///< extra `-var NAME VALUE`
  bool quiet = false;
  bool force = false;  ///< run again although run.json says "complete"
};

struct RunResult {
  std::int64_t final_step = 0;
  bool contact_reached = false, relax_met = false;
  double contacted = 0;  ///< contacted fraction away from the particles, final state
  std::int64_t away_atoms = 0;
  double max_displacement = 0;  ///< A over the last motion interval
  double seconds = 0;
};

/// `delam atomistic run`: run the deck in `dir` with LAMMPS (argument vector, never a shell),
/// streaming progress (stage, step, rate, ETA) to stderr. run.json goes "running" -> "complete"
/// or "failed" (message = the one-line reason). Final dump and data appear under their names only
/// when the run completed. Throws delam::Error (one line, naming the log) on any failure.
RunResult run(const std::filesystem::path& dir, const RunOptions& options, std::ostream& report);

struct SlurmOptions {
  int nodes = 1;
  int ntasks = 1;                    ///< MPI ranks in all
  std::string time = "24:00:00";     ///< sbatch --time
  std::string partition;             ///< empty: the cluster default
  std::string account;               ///< empty: none
  std::string launcher = "srun";     ///< "srun" or "mpirun"
  std::string lmp = "lmp";           ///< the LAMMPS executable on the cluster
  std::vector<std::string> modules;  ///< `module load` lines
};

/// `delam atomistic run --emit slurm`: write dir/job.slurm, an sbatch script that runs the deck
/// unmodified (srun|mpirun lmp -in in.atomistic.lmp), and list it in run.json.
void emit_slurm(const std::filesystem::path& dir, const SlurmOptions& options,
                std::ostream& report);

}  // namespace delam::atomistic
