#pragma once
// The three ways `delam coarse run` reaches a state, with checkpoints and resume.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "delam/coarse/minimize.hpp"
#include "delam/coarse/protocol.hpp"
#include "delam/common/error.hpp"

namespace delam::coarse {

enum class Integrator {
  damped,  ///< the paper's protocol: damped velocity Verlet, stop on its displacement criterion
  fast,    ///< the damped trajectory until it only creeps; then cycles of extrapolation along its
           ///< slowest decaying mode, each followed by a genuine damped criterion chunk
  fire,    ///< FIRE 2.0 from the flat start: the nearest low-energy equilibrium (another question)
};
const char* to_string(Integrator i);

/// Where a run stands, for an in-process caller's progress callback (the Python module).
struct RunProgress {
  std::int64_t step = 0;        ///< timestep counter (fire: iteration)
  std::int64_t chunks = 0;      ///< criterion chunks done
  double max_displacement = 0;  ///< A, over the last criterion chunk (fire: 0)
  double max_force = 0;         ///< eV/A, potential terms
  /// Wall-clock seconds left: toward --steps, or the geometric-decay estimate of the chunks to
  /// the criterion; NaN when unknown.
  double eta_seconds = 0;
};

/// Thrown by run_to_state when RunSettings::progress asked it to stop; the state of that chunk
/// end (fire: that iteration) was checkpointed first, so a resume continues from there.
class RunStopped : public Error {
 public:
  using Error::Error;
};

struct RunSettings {
  Integrator integrator = Integrator::damped;
  std::optional<std::int64_t> steps;  ///< damped/fast: exact step budget; fire: iteration budget
  int threads = 1;
  bool quiet = false;
  /// fast: start extrapolating once a criterion chunk moved less than this, A.
  double fast_handover = 0.5;
  /// fast: extrapolate only when successive displacements point the same way (cosine above).
  double fast_min_cosine = 0.95;
  /// fast: largest particle move of one extrapolation, A (then shortened further where it would
  /// cross the substrate plane or enter a nanoparticle).
  double fast_max_jump = 2.0;
  double fire_tolerance = 1e-6;  ///< eV/A (see README: the damped criterion's residual)
  /// Flushes the caller's trajectory record and returns its length (stored in checkpoints).
  std::function<std::int64_t()> trajectory_sync;
  std::int64_t checkpoint_steps = 0;  ///< checkpoint at the first chunk end after this many steps
  double checkpoint_minutes = 5.0;    ///< ... or after this much wall time (0: off)
  /// Called after every criterion chunk (fire: every 1000 iterations); returning false writes a
  /// checkpoint there and throws RunStopped, except on the chunk that ends the run (or the fast
  /// integrator's head) anyway, where it is ignored: the caller sees the run complete and acts
  /// on its own request. Empty: never called.
  std::function<bool(const RunProgress&)> progress;
  /// Polled every 1024 steps inside criterion chunks (damped, fast); true throws RunStopped at
  /// once, without a new checkpoint: the last one stays, as after a kill. Empty: never polled.
  std::function<bool()> interrupted;
};

/// What a run did, for summary.json and the report.
struct RunOutcome {
  Integrator integrator = Integrator::damped;
  std::int64_t steps = 0;            ///< damped timesteps (fast: head + verification)
  std::int64_t fire_iterations = 0;  ///< fire: FIRE iterations; fast: extrapolations
  std::int64_t chunks = 0;
  /// fast: extrapolations shortened, and ones not made, because they would have taken a
  /// particle through the substrate plane or into a nanoparticle (docs/dynamics.md)
  std::int64_t fast_jumps_shortened = 0, fast_jumps_rejected = 0;
  /// damped/fast: the paper's criterion held at the end, on a whole criterion chunk (a run cut
  /// short by --steps in the middle of a chunk has not met it, whatever that chunk moved)
  bool criterion_met = false;
  /// the run ended because it used up --steps (fire: iterations) before its criterion
  bool stopped_by_steps = false;
  bool fire_converged = false;
  double last_max_displacement = 0;  ///< A
  double max_force = 0;              ///< eV/A
  double wall_seconds = 0;           ///< including time before a resume
  bool resumed = false;
  /// lj approach stage (coarse.approach_force > 0): the step it ended at and whether it met the
  /// criterion (0 / false when there is none, or a --resume started past it)
  std::int64_t approach_steps = 0;
  bool approach_criterion_met = false;
  Energies energy;
};

/// Called after every criterion chunk / FIRE report, for trajectory output.
using FrameSink = std::function<void(const System&, const ChunkStatus&)>;

/// Run `sys` (a flat start, or the state of `checkpoint_file` when it exists and resume is set)
/// to a state. Checkpoints go to `checkpoint_file` (atomically). Throws delam::Error on
/// explosions (with the step and particle) and InputError on a checkpoint of another scenario.
RunOutcome run_to_state(System& sys, std::uint64_t scenario_hash,
                        const scenario::CoarseParams& params, const RunSettings& settings,
                        const std::filesystem::path& checkpoint_file, bool resume,
                        const FrameSink& frames);

}  // namespace delam::coarse
