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

}  // namespace

RunOutcome run_to_state(System& sys, std::uint64_t scenario_hash,
                        const scenario::CoarseParams& params, const RunSettings& settings,
                        const fs::path& checkpoint_file, bool resume, const FrameSink& frames) {
  RunOutcome out;
  out.integrator = settings.integrator;
  std::optional<Checkpoint> ck;
  if (resume && fs::exists(checkpoint_file)) {
    ck = read_checkpoint(checkpoint_file);
    if (ck->scenario_hash != scenario_hash)
      throw InputError(checkpoint_file.string(), 0,
                       "the checkpoint belongs to another scenario (its input hash differs)");
    if (ck->integrator != to_string(settings.integrator))
      throw InputError(checkpoint_file.string(), 0,
                       fmt::format("the checkpoint is of a --integrator {} run, not {}",
                                   ck->integrator, to_string(settings.integrator)));
    if (ck->x.size() != sys.state.x.size())
      throw InputError(checkpoint_file.string(), 0,
                       fmt::format("corrupted checkpoint: {} particles, the scenario has {}",
                                   ck->x.size(), sys.state.x.size()));
    sys.state.x = ck->x;
    sys.state.v = ck->v;
    sys.step = ck->step;
    out.resumed = true;
  }
  Checkpointer saver(checkpoint_file, scenario_hash, settings.integrator, settings,
                     ck ? ck->elapsed_seconds : 0.0);

  ProtocolOptions popt;
  popt.snapshot_interval = params.snapshot_interval;
  popt.tolerance = params.displacement_tolerance;
  popt.max_steps = settings.steps ? *settings.steps : params.max_steps;
  popt.quiet = settings.quiet;
  popt.label = settings.integrator == Integrator::fast ? "coarse fast" : "coarse damped";
  if (settings.steps) popt.target_steps = *settings.steps;
  popt.threads = settings.threads;
  popt.chunks_done = ck ? ck->chunks : 0;
  if (settings.steps)
    popt.tolerance = 0;  // exactly N steps; the criterion is reported, not applied

  std::int64_t last_chunk_steps = 0;  // the criterion is judged on whole chunks only
  auto damped_phase = [&](const std::string& phase, double stop_below) {
    popt.stop_below = stop_below;
    std::int64_t chunk_start = sys.step;
    popt.on_chunk = [&](const System& s, const ChunkStatus& st) {
      last_chunk_steps = s.step - chunk_start;
      chunk_start = s.step;
      if (frames) frames(s, st);
      if (saver.due(s.step)) saver.write(s, phase, st.chunks, st.max_displacement);
    };
    ProtocolResult r = run_damped_protocol(sys, popt);
    popt.chunks_done = r.chunks;
    out.steps = r.steps;
    out.chunks = r.chunks;
    out.last_max_displacement = r.last_max_displacement;
    out.max_force = r.max_force;
    out.energy = r.energy;
    out.criterion_met = settings.steps
                            ? r.chunks > 0 && last_chunk_steps == params.snapshot_interval &&
                                  r.last_max_displacement < params.displacement_tolerance
                            : r.criterion_met;
    return r;
  };

  auto fire_phase = [&](const std::string& phase, std::int64_t max_iterations) {
    FireOptions fo;
    fo.force_tolerance = settings.fire_tolerance;
    fo.max_iterations = max_iterations;
    fo.threads = settings.threads;
    fo.quiet = settings.quiet;
    if (settings.steps) fo.progress_total = *settings.steps;
    fo.checkpoint_every = 1000;
    fo.on_checkpoint = [&](const FireState& st) {
      if (!saver.due(sys.step)) return;
      saver.write(sys, phase, popt.chunks_done, out.last_max_displacement,
                  {static_cast<double>(st.iteration), st.dt, st.alpha,
                   static_cast<double>(st.positive), static_cast<double>(st.negative)},
                  &st.x, &st.v);
    };
    FireState resumed;
    if (ck && ck->phase == phase) {
      resumed = fire_state_from(*ck);
      fo.resume = &resumed;
    }
    const FireResult r = minimize_fire(sys, fo);
    out.fire_iterations = r.iterations;
    out.fire_converged = r.converged;
    out.max_force = r.max_force;
    out.energy = r.energy;
    if (frames) frames(sys, ChunkStatus{sys.step, popt.chunks_done, 0.0, r.max_force, r.energy});
    return r;
  };

  const std::string start_phase = ck ? ck->phase : "";
  switch (settings.integrator) {
    case Integrator::damped:
      damped_phase("damped", 0);
      break;
    case Integrator::fire:
      fire_phase("fire", settings.steps ? *settings.steps : 2000000);
      break;
    case Integrator::fast: {
      // 1. The damped trajectory itself, until a chunk moves less than the hand-over distance.
      if (start_phase.empty() || start_phase == "head") {
        const ProtocolResult head = damped_phase("head", settings.fast_handover);
        if (head.criterion_met || !head.stopped_below) break;  // met already, or out of steps
      }
      // 2. The creeping tail, accelerated. Each criterion chunk is run as two halves (x0 -> x1
      //    -> x2); the criterion is judged on the chunk (|x2 - x0|), and if it is not met, the
      //    slowest decaying mode is extrapolated to where it is heading: the geometric series
      //    x2 + r/(1-r) (x2 - x1), with r = (x2-x1).(x1-x0) / |x1-x0|^2, when successive halves
      //    point the same way. The criterion is only ever judged on damped dynamics.
      DampedDynamics md(sys, settings.threads);
      const std::int64_t half = std::max<std::int64_t>(1, params.snapshot_interval / 2);
      Progress progress("coarse fast", settings.steps ? *settings.steps : 0, 2.0, settings.quiet,
                        sys.step);
      md.on_block = [&](std::int64_t step) {
        progress.heartbeat(step, fmt::format("inside criterion chunk {}", popt.chunks_done + 1));
      };
      while (sys.step + 2 * half <= popt.max_steps) {
        const std::vector<Vec3> x0 = sys.state.x;
        md.run(half);
        const std::vector<Vec3> x1 = sys.state.x;
        md.run(params.snapshot_interval - half);
        ++popt.chunks_done;
        const double d = max_displacement(sys.state.x, x0);
        ChunkStatus status{sys.step, popt.chunks_done, d, 0, {}};
        status.energy = md.energies(&status.max_force);
        if (frames) frames(sys, status);
        out.steps = sys.step;
        out.chunks = popt.chunks_done;
        out.last_max_displacement = d;
        out.max_force = status.max_force;
        out.energy = status.energy;
        if (d < params.displacement_tolerance) {
          out.criterion_met = true;
          break;
        }
        double d11 = 0, d12 = 0, d22 = 0;
        for (std::size_t i = 0; i < x0.size(); ++i) {
          const Vec3 a1 = x1[i] - x0[i], a2 = sys.state.x[i] - x1[i];
          d11 += dot(a1, a1), d12 += dot(a1, a2), d22 += dot(a2, a2);
        }
        const double ratio = d11 > 0 ? d12 / d11 : 0,
                     cosine = d11 > 0 && d22 > 0 ? d12 / std::sqrt(d11 * d22) : 0;
        double jump_max = 0;
        // Jump along the slowest mode, but only to where the damped run would be a chunk before it
        // meets the criterion (its chunk displacement d R^k falls to the tolerance, R = r^2 per
        // chunk): the genuine chunk that follows then ends where the damped run ends, not at the
        // equilibrium it is still creeping toward.
        double chunks_ahead = 0;
        if (cosine > settings.fast_min_cosine && ratio > 0 && ratio < 0.999)
          chunks_ahead =
              std::floor(std::log(params.displacement_tolerance / d) / std::log(ratio * ratio)) - 1;
        if (chunks_ahead >= 1) {
          double scale = ratio * (1 - std::pow(ratio, 2 * chunks_ahead)) / (1 - ratio);
          for (std::size_t i = 0; i < x0.size(); ++i)
            jump_max = std::max(jump_max, norm(sys.state.x[i] - x1[i]));
          jump_max *= scale;
          if (jump_max > settings.fast_max_jump)
            scale *= settings.fast_max_jump / jump_max, jump_max = settings.fast_max_jump;
          for (std::size_t i = 0; i < x0.size(); ++i) {
            sys.state.x[i] += scale * (sys.state.x[i] - x1[i]);
            sys.state.v[i] = {};
          }
          ++out.fire_iterations;  // extrapolations
        }
        progress.message(fmt::format(
            "tail: {}, max displacement {:.3e} A per {} steps, max |F| {:.3e} eV/A; "
            "extrapolated {:.3g} A, {:.0f} chunks ahead (decay ratio {:.4f} per {} steps, "
            "cosine {:.3f})",
            progress.total() > 0 ? progress.toward_total(sys.step)
                                 : fmt::format("step {}", sys.step),
            d, params.snapshot_interval, status.max_force, jump_max, std::max(0.0, chunks_ahead),
            ratio, half, cosine));
        if (saver.due(sys.step)) saver.write(sys, "tail", popt.chunks_done, d);
      }
      break;
    }
  }
  if (settings.steps)
    out.stopped_by_steps = settings.integrator == Integrator::fire
                               ? !out.fire_converged && out.fire_iterations >= *settings.steps
                               : !out.criterion_met;
  out.wall_seconds = saver.elapsed();
  return out;
}

}  // namespace delam::coarse
