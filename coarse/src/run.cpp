#include "delam/coarse/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "delam/coarse/checkpoint.hpp"
#include "delam/coarse/dynamics.hpp"
#include "delam/common/error.hpp"
#include "delam/common/progress.hpp"

namespace delam::coarse {
namespace fs = std::filesystem;

const char* to_string(Integrator i) {
  switch (i) {
    case Integrator::damped:
      return "damped";
    case Integrator::fast:
      return "fast";
    case Integrator::fire:
      return "fire";
  }
  return "?";
}

namespace {

using clock_type = std::chrono::steady_clock;

/// Decides when to checkpoint (first chunk end after N steps or M minutes) and writes them.
class Checkpointer {
 public:
  Checkpointer(fs::path file, std::uint64_t hash, Integrator integrator, const RunSettings& s,
               double elapsed_before)
      : file_(std::move(file)),
        hash_(hash),
        integrator_(integrator),
        settings_(s),
        before_(elapsed_before),
        start_(clock_type::now()),
        last_(start_) {}

  double elapsed() const {
    return before_ + std::chrono::duration<double>(clock_type::now() - start_).count();
  }

  bool due(std::int64_t step) const {
    const double minutes = std::chrono::duration<double>(clock_type::now() - last_).count() / 60;
    return (settings_.checkpoint_steps > 0 && step - last_step_ >= settings_.checkpoint_steps) ||
           (settings_.checkpoint_minutes > 0 && minutes >= settings_.checkpoint_minutes);
  }

  void write(const System& sys, const std::string& phase, std::int64_t chunks,
             double last_displacement, std::vector<double> scalars = {},
             const std::vector<Vec3>* x = nullptr, const std::vector<Vec3>* v = nullptr) {
    Checkpoint c;
    c.scenario_hash = hash_;
    c.integrator = to_string(integrator_);
    c.phase = phase;
    c.step = sys.step;
    c.chunks = chunks;
    c.last_max_displacement = last_displacement;
    c.elapsed_seconds = elapsed();
    c.scalars = std::move(scalars);
    c.x = x ? *x : sys.state.x;
    c.v = v ? *v : sys.state.v;
    if (settings_.trajectory_sync) c.trajectory_bytes = settings_.trajectory_sync();
    write_checkpoint(file_, c);
    last_ = clock_type::now();
    last_step_ = sys.step;
  }

 private:
  fs::path file_;
  std::uint64_t hash_;
  Integrator integrator_;
  RunSettings settings_;
  double before_;
  clock_type::time_point start_, last_;
  std::int64_t last_step_ = 0;
};

FireState fire_state_from(const Checkpoint& c) {
  if (c.scalars.size() != 5)
    throw InputError("checkpoint", 0, "corrupted checkpoint: FIRE state has the wrong size");
  return {static_cast<std::int64_t>(c.scalars[0]),
          c.scalars[1],
          c.scalars[2],
          static_cast<int>(c.scalars[3]),
          static_cast<int>(c.scalars[4]),
          c.x,
          c.v};
}

/// Asks settings.progress whether to go on after a chunk end (fire: iteration) at `step`; the ETA
/// is toward --steps, or (no --steps) the chunks the displacement's geometric decay from
/// `previous` to `now` still needs to reach the tolerance. Returns true when there is no callback.
class ProgressCallback {
 public:
  ProgressCallback(const RunSettings& s, double tolerance, std::int64_t interval,
                   std::int64_t first_step)
      : settings_(s), tolerance_(tolerance), interval_(interval), first_(first_step) {}

  bool go_on(std::int64_t step, std::int64_t chunks, double displacement, double max_force) {
    if (!settings_.progress) return true;
    RunProgress p{step, chunks, displacement, max_force, std::nan("")};
    const double elapsed = std::chrono::duration<double>(clock_type::now() - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(step - first_) / elapsed : 0;
    if (rate > 0 && settings_.steps)
      p.eta_seconds =
          static_cast<double>(std::max<std::int64_t>(0, *settings_.steps - step)) / rate;
    else if (rate > 0 && previous_ > displacement && displacement > tolerance_)
      p.eta_seconds =
          std::ceil(std::log(displacement / tolerance_) / std::log(previous_ / displacement)) *
          static_cast<double>(interval_) / rate;
    previous_ = displacement;
    return settings_.progress(p);
  }

 private:
  const RunSettings& settings_;
  double tolerance_;
  std::int64_t interval_, first_;
  double previous_ = 0;
  clock_type::time_point start_ = clock_type::now();
};

RunStopped stopped_at(std::int64_t step) {
  return RunStopped(
      fmt::format("stopped by the caller at step {}; the checkpoint there resumes the run", step));
}

/// Restores the state of an interrupted run from its checkpoint (x, v, step), when resume is
/// set and the file exists; refuses a checkpoint of another scenario (input hash), another
/// integrator or another particle count. Returns the checkpoint read (nullopt: fresh start).
std::optional<Checkpoint> restore_checkpoint(System& sys, std::uint64_t scenario_hash,
                                             Integrator integrator, const fs::path& checkpoint_file,
                                             bool resume) {
  if (!resume || !fs::exists(checkpoint_file)) return std::nullopt;
  Checkpoint ck = read_checkpoint(checkpoint_file);
  check_checkpoint_matches(ck, checkpoint_file, scenario_hash, to_string(integrator),
                           sys.state.x.size());
  sys.state.x = ck.x;
  sys.state.v = ck.v;
  sys.step = ck.step;
  return ck;
}

/// The damped-protocol options of a run: the [coarse] criterion (snapshot_interval steps per
/// chunk, displacement_tolerance A), max_steps (or exactly --steps, with the criterion reported
/// but not applied), and the chunk count to continue from after a resume.
ProtocolOptions protocol_options(const scenario::CoarseParams& params, const RunSettings& settings,
                                 const std::optional<Checkpoint>& ck) {
  ProtocolOptions popt;
  popt.snapshot_interval = params.snapshot_interval;
  popt.tolerance = params.displacement_tolerance;
  popt.max_steps = settings.steps ? *settings.steps : params.max_steps;
  popt.quiet = settings.quiet;
  popt.label = settings.integrator == Integrator::fast ? "coarse fast" : "coarse damped";
  if (settings.steps) popt.target_steps = *settings.steps;
  popt.threads = settings.threads;
  popt.chunks_done = ck ? ck->chunks : 0;
  if (settings.interrupted)
    popt.poll = [&settings] {
      if (settings.interrupted())
        throw RunStopped(
            "interrupted inside a criterion chunk; the last checkpoint (if any) resumes the run");
    };
  if (settings.steps)
    popt.tolerance = 0;  // exactly N steps; the criterion is reported, not applied
  return popt;
}

/// Everything the phases of one run share: the system, its parameters and settings, the
/// damped-protocol options (chunks_done carries across phases), the checkpoint writer and the
/// checkpoint resumed from, the frame sink and the outcome being filled in.
struct RunContext {
  System& sys;
  const scenario::CoarseParams& params;
  const RunSettings& settings;
  const std::optional<Checkpoint>& ck;
  const FrameSink& frames;
  ProtocolOptions popt;
  Checkpointer saver;
  RunOutcome& out;
  ProgressCallback progress;
};

/// Damped dynamics (the paper's protocol) until the criterion is met, a chunk moves less than
/// stop_below A (0: never), or the steps run out; checkpoints as `phase`. Fills the outcome's
/// steps, chunks, last displacement, force, energy and criterion_met (with --steps: judged on
/// the last whole chunk).
ProtocolResult damped_phase(RunContext& c, const std::string& phase, double stop_below) {
  std::int64_t last_chunk_steps = 0;  // the criterion is judged on whole chunks only
  c.popt.stop_below = stop_below;
  std::int64_t chunk_start = c.sys.step;
  c.popt.on_chunk = [&](const System& s, const ChunkStatus& st) {
    last_chunk_steps = s.step - chunk_start;
    chunk_start = s.step;
    if (c.frames) c.frames(s, st);
    // A stop request on the chunk that ends the phase anyway (criterion, stop_below, the step
    // budget) is left to the caller: a checkpoint there would not resume to the same outcome.
    const double d = st.max_displacement;
    const bool last = s.step >= c.popt.max_steps ||
                      (last_chunk_steps == c.popt.snapshot_interval &&
                       (d < c.popt.tolerance || (c.popt.stop_below > 0 && d < c.popt.stop_below)));
    const bool go_on = c.progress.go_on(s.step, st.chunks, d, st.max_force) || last;
    if (!go_on || c.saver.due(s.step)) c.saver.write(s, phase, st.chunks, st.max_displacement);
    if (!go_on) throw stopped_at(s.step);
  };
  ProtocolResult r = run_damped_protocol(c.sys, c.popt);
  c.popt.chunks_done = r.chunks;
  c.out.steps = r.steps;
  c.out.chunks = r.chunks;
  c.out.last_max_displacement = r.last_max_displacement;
  c.out.max_force = r.max_force;
  c.out.energy = r.energy;
  c.out.criterion_met = c.settings.steps
                            ? r.chunks > 0 && last_chunk_steps == c.params.snapshot_interval &&
                                  r.last_max_displacement < c.params.displacement_tolerance
                            : r.criterion_met;
  return r;
}

/// The lj adhesion's approach stage (params.approach_force > 0, already x c^2): damped dynamics
/// to the criterion with a downward force of approach_force eV/A on every particle on top of the
/// lj wall, checkpointed as phase "approach"; the push is then removed, so the phases that follow
/// run the pure lj model from this state (the final state is an equilibrium of the lj model
/// alone; the push only chooses the path). Why: the lj wall acts below its cutoff only (model A's
/// 4 A at smoke size), and the flat start lies start_gap above the tallest particle, out of its
/// reach. The push is one more constant force on every particle, appended to the model's nuclei
/// for the stage (its energy is in the nuclei term while it acts), as the deck's `fix addforce`.
void approach_phase(RunContext& c) {
  ConstantForce push;
  push.force = {0, 0, -c.params.approach_force};
  push.members.resize(c.sys.state.x.size());
  for (std::size_t i = 0; i < push.members.size(); ++i) push.members[i] = static_cast<int>(i);
  c.sys.model.nuclei.push_back(std::move(push));
  struct Remove {  // also when the stage throws (a stop request): the system stays the model's
    Model& m;
    ~Remove() { m.nuclei.pop_back(); }
  } remove{c.sys.model};
  // The stage ends on the paper's criterion even under --steps (whose tolerance 0 would make the
  // whole run the approach): --steps N then cuts the same trajectory a free run follows.
  const double tolerance = c.popt.tolerance;
  c.popt.tolerance = c.params.displacement_tolerance;
  damped_phase(c, "approach", 0);
  c.popt.tolerance = tolerance;
  c.out.approach_steps = c.sys.step;
  c.out.approach_criterion_met = c.out.criterion_met;
}

/// FIRE minimisation (at most max_iterations, to max |F| < fire_tolerance eV/A), resumed from
/// the checkpoint's FIRE state when it was written in this phase; checkpoints every 1000
/// iterations when due. Fills fire_iterations, fire_converged, force and energy; one frame.
FireResult fire_phase(RunContext& c, const std::string& phase, std::int64_t max_iterations) {
  FireOptions fo;
  fo.force_tolerance = c.settings.fire_tolerance;
  fo.max_iterations = max_iterations;
  fo.threads = c.settings.threads;
  fo.quiet = c.settings.quiet;
  if (c.settings.steps) fo.progress_total = *c.settings.steps;
  fo.checkpoint_every = 1000;
  fo.on_checkpoint = [&](const FireState& st) {
    const bool go_on = c.progress.go_on(st.iteration, c.popt.chunks_done, 0.0, 0.0);
    if (go_on && !c.saver.due(c.sys.step)) return;
    c.saver.write(c.sys, phase, c.popt.chunks_done, c.out.last_max_displacement,
                  {static_cast<double>(st.iteration), st.dt, st.alpha,
                   static_cast<double>(st.positive), static_cast<double>(st.negative)},
                  &st.x, &st.v);
    if (!go_on) throw stopped_at(st.iteration);
  };
  FireState resumed;
  if (c.ck && c.ck->phase == phase) {
    resumed = fire_state_from(*c.ck);
    fo.resume = &resumed;
  }
  const FireResult r = minimize_fire(c.sys, fo);
  c.out.fire_iterations = r.iterations;
  c.out.fire_converged = r.converged;
  c.out.max_force = r.max_force;
  c.out.energy = r.energy;
  if (c.frames)
    c.frames(c.sys, ChunkStatus{c.sys.step, c.popt.chunks_done, 0.0, r.max_force, r.energy});
  return r;
}

/// The slowest-mode extrapolation of one fast-tail chunk x0 -> x1 -> x2 (= sys.state.x, two
/// halves): ratio r = (x2-x1).(x1-x0) / |x1-x0|^2 and cosine of the two halves; when they point
/// the same way (cosine > fast_min_cosine, 0 < r < 0.999), x2 jumps along x2 - x1 by the
/// geometric series r (1 - r^(2n)) / (1 - r) to where the damped run would be n chunks later, n
/// = chunks_ahead, one chunk before its displacement d R^n (R = r^2 per chunk) reaches the
/// tolerance; the largest jump is capped at fast_max_jump A, then halved until it respects the
/// one-sided constraints (constraint_violation), and the velocities are zeroed. A jump that
/// still violates one at one chunk's worth (scale r (1 + r)) is not made: the state and the
/// velocities are left as they are and the damped chunks go on.
struct TailJump {
  double ratio = 0, cosine = 0;
  double chunks_ahead = 0;    ///< n (< 1: no jump due)
  double jump_max = 0;        ///< largest particle jump made, A (0 when none)
  int halvings = 0;           ///< times the jump was halved for the constraints
  bool rejected = false;      ///< a jump was due but even one chunk's worth crossed a constraint
  std::int64_t blocker = -1;  ///< a particle that limited the jump (index; -1: none)
  bool made() const { return jump_max > 0; }  // (chunks_ahead >= 1 implies a nonzero step)
};

/// The first particle (index; -1: none) that x + scale u (x, u: N positions and directions, A)
/// takes across a one-sided constraint that the linear extrapolation knows nothing of. With h
/// the signed clearance of a particle from the constraint's range (h < 0: in contact), a jump
/// may leave it no less than min(h / 2, h - slack): a particle outside closes at most half its
/// gap, one in contact deepens by at most `slack` A (the criterion's tolerance, so that a
/// creeping contact goes on). A harmonic range entered at rest returns its energy as a bounce;
/// a jump into it is a kick the damped run never gave.
///  - the substrate wall: h = z - r_c (r_c its range); and never below z / 2 (z = 0 is refused
///    by the force field, as by LAMMPS);
///  - a nanoparticle (sphere of radius R at c): h = |x - c| - R (in-plane minimum image).
std::int64_t constraint_violation(const System& sys, const std::vector<Vec3>& x,
                                  const std::vector<Vec3>& u, double scale, double slack) {
  auto allowed = [slack](double h, double h_new) { return h_new >= std::min(0.5 * h, h - slack); };
  const double rc = sys.model.wall.cutoff;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dz = scale * u[i].z;
    if (dz >= 0) continue;
    const double z = x[i].z, z_new = z + dz;
    if (z_new < 0.5 * z || !allowed(z - rc, z_new - rc)) return static_cast<std::int64_t>(i);
  }
  const SimBox& box = sys.model.box;
  for (const SphereIndenter& ind : sys.model.indenters)
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vec3 step = scale * u[i];
      const Vec3 d = box.delta(x[i], ind.center);
      const double h = norm(d) - ind.radius;
      if (h - norm(step) >= std::min(0.5 * h, h - slack)) continue;  // cannot reach the bound
      if (!allowed(h, norm(d + step) - ind.radius)) return static_cast<std::int64_t>(i);
    }
  return -1;
}

TailJump extrapolate_slowest_mode(System& sys, const std::vector<Vec3>& x0,
                                  const std::vector<Vec3>& x1, double d, double tolerance,
                                  const RunSettings& settings) {
  TailJump j;
  double d11 = 0, d12 = 0, d22 = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const Vec3 a1 = x1[i] - x0[i], a2 = sys.state.x[i] - x1[i];
    d11 += dot(a1, a1), d12 += dot(a1, a2), d22 += dot(a2, a2);
  }
  j.ratio = d11 > 0 ? d12 / d11 : 0;
  j.cosine = d11 > 0 && d22 > 0 ? d12 / std::sqrt(d11 * d22) : 0;
  const double ratio = j.ratio;
  // Jump along the slowest mode, but only to where the damped run would be a chunk before it
  // meets the criterion (its chunk displacement d R^k falls to the tolerance, R = r^2 per
  // chunk): the genuine chunk that follows then ends where the damped run ends, not at the
  // equilibrium it is still creeping toward.
  if (j.cosine > settings.fast_min_cosine && ratio > 0 && ratio < 0.999)
    j.chunks_ahead = std::floor(std::log(tolerance / d) / std::log(ratio * ratio)) - 1;
  if (j.chunks_ahead < 1) return j;
  double scale = ratio * (1 - std::pow(ratio, 2 * j.chunks_ahead)) / (1 - ratio);
  double step_max = 0;  // largest |x2 - x1|
  std::vector<Vec3> u(x0.size());
  for (std::size_t i = 0; i < x0.size(); ++i) {
    u[i] = sys.state.x[i] - x1[i];
    step_max = std::max(step_max, norm(u[i]));
  }
  j.jump_max = step_max * scale;  // (the arithmetic of the unconstrained jump, bit for bit)
  if (j.jump_max > settings.fast_max_jump)
    scale *= settings.fast_max_jump / j.jump_max, j.jump_max = settings.fast_max_jump;
  // The one-sided constraints: halve the jump until none is crossed, down to one chunk's worth.
  const double one_chunk = ratio * (1 + ratio);
  for (std::int64_t b; (b = constraint_violation(sys, sys.state.x, u, scale, tolerance)) >= 0;) {
    j.blocker = b;
    if (scale <= one_chunk) {
      j.rejected = true;
      j.jump_max = 0;
      return j;
    }
    scale = std::max(0.5 * scale, one_chunk);
    j.jump_max = step_max * scale;
    ++j.halvings;
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    sys.state.x[i] += scale * u[i];
    sys.state.v[i] = {};
  }
  return j;
}

/// The fast integrator's creeping tail, accelerated: each criterion chunk is run as two halves
/// (x0 -> x1 -> x2) of damped dynamics; the criterion is judged on the chunk (|x2 - x0|, so only
/// ever on damped dynamics), and if it is not met the slowest decaying mode is extrapolated
/// (extrapolate_slowest_mode; counted in out.fire_iterations). Runs until the criterion or
/// max_steps; checkpoints as "tail".
void accelerated_tail(RunContext& c) {
  System& sys = c.sys;
  const auto& params = c.params;
  const auto& settings = c.settings;
  DampedDynamics md(sys, settings.threads);
  const std::int64_t half = std::max<std::int64_t>(1, params.snapshot_interval / 2);
  Progress progress("coarse fast", settings.steps ? *settings.steps : 0, 2.0, settings.quiet,
                    sys.step);
  md.on_block = [&](std::int64_t step) {
    progress.heartbeat(step, fmt::format("inside criterion chunk {}", c.popt.chunks_done + 1));
    if (c.popt.poll) c.popt.poll();
  };
  while (sys.step + 2 * half <= c.popt.max_steps) {
    const std::vector<Vec3> x0 = sys.state.x;
    md.run(half);
    const std::vector<Vec3> x1 = sys.state.x;
    md.run(params.snapshot_interval - half);
    ++c.popt.chunks_done;
    const double d = max_displacement(sys.state.x, x0);
    ChunkStatus status{sys.step, c.popt.chunks_done, d, 0, {}};
    status.energy = md.energies(&status.max_force);
    if (c.frames) c.frames(sys, status);
    c.out.steps = sys.step;
    c.out.chunks = c.popt.chunks_done;
    c.out.last_max_displacement = d;
    c.out.max_force = status.max_force;
    c.out.energy = status.energy;
    // As in damped_phase: the chunk that ends the run is not stopped (the caller is told).
    const bool go_on = c.progress.go_on(sys.step, c.popt.chunks_done, d, status.max_force) ||
                       sys.step + 2 * half > c.popt.max_steps;
    if (d < params.displacement_tolerance) {
      c.out.criterion_met = true;
      break;
    }
    const TailJump j =
        extrapolate_slowest_mode(sys, x0, x1, d, params.displacement_tolerance, settings);
    if (j.made()) ++c.out.fire_iterations;  // extrapolations
    if (j.made() && j.halvings > 0) ++c.out.fast_jumps_shortened;
    if (j.rejected) ++c.out.fast_jumps_rejected;
    const std::string limited =
        j.rejected       ? fmt::format("; rejected: particle {} would cross a constraint",
                                       sys.ids[static_cast<std::size_t>(j.blocker)])
        : j.halvings > 0 ? fmt::format("; halved {} times for particle {} (constraint)", j.halvings,
                                       sys.ids[static_cast<std::size_t>(j.blocker)])
                         : std::string();
    progress.message(fmt::format(
        "tail: {}, max displacement {:.3e} A per {} steps, max |F| {:.3e} eV/A; "
        "extrapolated {:.3g} A, {:.0f} chunks ahead (decay ratio {:.4f} per {} steps, "
        "cosine {:.3f}){}",
        progress.total() > 0 ? progress.toward_total(sys.step) : fmt::format("step {}", sys.step),
        d, params.snapshot_interval, status.max_force, j.jump_max, std::max(0.0, j.chunks_ahead),
        j.ratio, half, j.cosine, limited));
    if (!go_on || c.saver.due(sys.step)) c.saver.write(sys, "tail", c.popt.chunks_done, d);
    if (!go_on) throw stopped_at(sys.step);
  }
}

}  // namespace

RunOutcome run_to_state(System& sys, std::uint64_t scenario_hash,
                        const scenario::CoarseParams& params, const RunSettings& settings,
                        const fs::path& checkpoint_file, bool resume, const FrameSink& frames) {
  RunOutcome out;
  out.integrator = settings.integrator;
  const std::optional<Checkpoint> ck =
      restore_checkpoint(sys, scenario_hash, settings.integrator, checkpoint_file, resume);
  out.resumed = ck.has_value();
  RunContext c{sys,
               params,
               settings,
               ck,
               frames,
               protocol_options(params, settings, ck),
               Checkpointer(checkpoint_file, scenario_hash, settings.integrator, settings,
                            ck ? ck->elapsed_seconds : 0.0),
               out,
               ProgressCallback(settings, params.displacement_tolerance, params.snapshot_interval,
                                sys.step)};

  std::string start_phase = ck ? ck->phase : "";
  if (params.approach_force > 0 && (start_phase.empty() || start_phase == "approach")) {
    approach_phase(c);
    start_phase.clear();  // the integrator's own phases start afresh from the approached state
  }
  switch (settings.integrator) {
    case Integrator::damped:
      damped_phase(c, "damped", 0);
      break;
    case Integrator::fire:
      fire_phase(c, "fire", settings.steps ? *settings.steps : 2000000);
      break;
    case Integrator::fast: {
      // 1. The damped trajectory itself, until a chunk moves less than the hand-over distance.
      if (start_phase.empty() || start_phase == "head") {
        const ProtocolResult head = damped_phase(c, "head", settings.fast_handover);
        if (head.criterion_met || !head.stopped_below) break;  // met already, or out of steps
      }
      // 2. The creeping tail, accelerated.
      accelerated_tail(c);
      break;
    }
  }
  if (settings.steps)
    out.stopped_by_steps = settings.integrator == Integrator::fire
                               ? !out.fire_converged && out.fire_iterations >= *settings.steps
                               : !out.criterion_met;
  out.wall_seconds = c.saver.elapsed();
  return out;
}

}  // namespace delam::coarse
