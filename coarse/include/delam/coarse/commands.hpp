#pragma once
// The work behind `delam coarse ...`; the CLI only parses arguments and calls these.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>

#include "delam/coarse/run.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// `delam coarse eval`: read positions and topology from a LAMMPS data file, evaluate the
/// scenario's model as LAMMPS `run 0` would, write a sorted text dump to `out` (atomically) and
/// print the energy of every term to `report`.
void eval_data_file(const scenario::Scenario& s, const std::filesystem::path& data,
                    const std::filesystem::path& out, std::ostream& report);

/// `delam coarse run`'s options: the run's settings (integrator, --steps, threads, quiet,
/// checkpoints, fire tolerance: passed on as they are) and what only the command does.
struct RunOptions {
  RunSettings run;                    ///< its trajectory_sync is set by run_scenario
  bool resume = false;                ///< continue DIR.partial from its checkpoint
  std::int64_t trajectory_every = 1;  ///< record every k-th criterion chunk (0: final state only)
};

/// `delam coarse run`: from the flat start to a state (integrator: damped = the paper's protocol,
/// fast = the same state sooner, fire = nearest equilibrium). Writes into `dir` (built as
/// dir.partial with checkpoints, renamed when complete): final.data, final.dump, final.vtu,
/// trajectory.h5 (H5MD), summary.json, scenario.toml, run.json.
void run_scenario(const scenario::Scenario& s, const std::filesystem::path& dir,
                  const RunOptions& options, std::ostream& report);

/// `delam coarse export-lammps`: the model as a LAMMPS deck in `dir`.
void export_lammps(const scenario::Scenario& s, const std::filesystem::path& dir,
                   std::ostream& report);

}  // namespace delam::coarse
