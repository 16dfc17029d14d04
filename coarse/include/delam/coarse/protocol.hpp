#pragma once
// The paper's damped protocol: run until no particle moves more than a tolerance between two
// snapshots a fixed number of steps apart (Appendix A).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "delam/coarse/model.hpp"

namespace delam::coarse {

/// After each criterion chunk: where the run is.
struct ChunkStatus {
  std::int64_t step = 0;        ///< timestep counter after the chunk
  std::int64_t chunks = 0;      ///< chunks done (all runs)
  double max_displacement = 0;  ///< A, over the chunk
  double max_force = 0;         ///< eV/A, potential terms
  Energies energy;
};

struct ProtocolOptions {
  std::int64_t snapshot_interval = 10000;  ///< steps between snapshots
  double tolerance = 0.01;                 ///< A
  std::int64_t max_steps = 2000000;        ///< stop at this timestep counter (absolute)
  bool quiet = false;                      ///< no progress lines
  std::string label = "coarse damped";     ///< what the progress lines say is running
  std::int64_t target_steps = 0;  ///< --steps N: progress lines count toward N (0: the criterion)
  int threads = 1;                ///< threads of the lattice kernel
  /// Also stop (criterion not met) once a full chunk moved less than this, A (0: never). The
  /// fast integrator uses it to hand over to its minimizer.
  double stop_below = 0;
  /// Called after every chunk (outputs, checkpoints).
  std::function<void(const System&, const ChunkStatus&)> on_chunk;
  /// Called every 1024 steps inside chunks (it may throw to abandon the run).
  std::function<void()> poll;
  std::int64_t chunks_done = 0;  ///< when resuming
};

struct ProtocolResult {
  std::int64_t steps = 0;  ///< timestep counter at the end
  std::int64_t chunks = 0;
  bool criterion_met = false;
  bool stopped_below = false;        ///< ended by stop_below
  double last_max_displacement = 0;  ///< A, between the last two snapshots
  double max_force = 0;              ///< max |F| of the potential terms at the end, eV/A
  double wall_seconds = 0;
  Energies energy;
};

/// Run chunks of snapshot_interval steps (each a LAMMPS `run`, as the exported deck does) until
/// a full chunk moved no particle more than `tolerance`, or the step counter reaches max_steps.
ProtocolResult run_damped_protocol(System& sys, const ProtocolOptions& options);

/// The per-particle outputs of a state: potential forces (with damping at the current velocity,
/// as LAMMPS' `run 0` reports them), per-atom energy and stress/atom.
struct StateReport {
  Evaluation eval;
  std::vector<Vec3> force;
  std::vector<Virial> stress;  ///< bar*A^3
  double kinetic = 0;
};
StateReport report_state(const System& sys);

/// A LAMMPS text dump of the state, sorted by id: id type x y z fx fy fz pe sxx syy szz sxy sxz syz
/// (type 1 for every particle, so that ase can read it; stress/atom in bar*A^3).
std::string format_state_dump(const System& sys, const StateReport& report);

}  // namespace delam::coarse
