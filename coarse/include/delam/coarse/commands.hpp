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
  /// --from: start from this complete coarse run's final state (load_from_run), not the flat
  /// start; empty: the flat start. A --resume of such a run needs the same --from again.
  std::filesystem::path from;
  /// SIGINT/SIGTERM/SIGHUP leave run.json "interrupted" and end the process (InterruptedRunGuard).
  /// In-process callers with their own signal handling (Python) set false and stop the run
  /// through run.progress instead.
  bool signal_guard = true;
};

/// `delam coarse run`: from the flat start to a state (integrator: damped = the paper's protocol,
/// fast = the same state sooner, fire = nearest equilibrium). Writes into `dir` (built as
/// dir.partial with checkpoints, renamed when complete): final.data, final.dump, final.vtu,
/// trajectory.h5 (H5MD), summary.json, scenario.toml, run.json.
void run_scenario(const scenario::Scenario& s, const std::filesystem::path& dir,
                  const RunOptions& options, std::ostream& report);

/// `delam coarse snapshot`: frame `frame` (0 = the first, -1 = the last complete one) of the
/// trajectory record of an unfinished coarse run (`run`: DIR.partial, or DIR when only
/// DIR.partial exists) as a run directory `out` that `delam measure` reads: final.dump (the
/// frame's positions, A, with forces, eV/A, per-particle energy, eV, and stress, bar A^3,
/// evaluated there), scenario.toml and run.json with status "snapshot" and which frame of which
/// run it is. The record keeps no velocities: they come from the run's checkpoint when it is at
/// the frame's step (then final.dump is what a run stopped there writes); otherwise they are
/// zero, i.e. no damping force and no kinetic stress term, and run.json says so. Refuses a
/// complete run (its final state is what to measure), another model, an existing `out`, and a
/// record that does not fit the run's scenario (first frame not its flat start, or a checkpoint
/// of another scenario, particle count or record length).
void snapshot_run(const std::filesystem::path& run, const std::filesystem::path& out,
                  std::int64_t frame, std::ostream& report);

/// `delam coarse export-lammps`: the model as a LAMMPS deck in `dir`.
void export_lammps(const scenario::Scenario& s, const std::filesystem::path& dir,
                   std::ostream& report);

}  // namespace delam::coarse
