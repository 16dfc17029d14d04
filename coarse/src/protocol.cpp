#include "delam/coarse/protocol.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "delam/coarse/dynamics.hpp"
#include "delam/common/progress.hpp"
#include "delam/io/lammps_dump.hpp"

namespace delam::coarse {

ProtocolResult run_damped_protocol(System& sys, const ProtocolOptions& opt) {
  ProtocolResult result;
  result.chunks = opt.chunks_done;
  DampedDynamics md(sys, opt.threads);
  Progress progress(opt.label, opt.target_steps, 2.0, opt.quiet, sys.step);
  // A line at least every 30 s inside long chunks (a chunk of the 1.66 M-particle sheet takes
  // many minutes).
  md.on_block = [&](std::int64_t step) {
    progress.heartbeat(step, fmt::format("inside criterion chunk {}", result.chunks + 1));
    if (opt.poll) opt.poll();
  };
  std::vector<Vec3> snapshot;
  double previous = 0;
  while (sys.step < opt.max_steps) {
    const std::int64_t chunk = std::min(opt.snapshot_interval, opt.max_steps - sys.step);
    snapshot = sys.state.x;
    md.run(chunk);
    ++result.chunks;
    result.last_max_displacement = max_displacement(sys.state.x, snapshot);
    ChunkStatus status{sys.step, result.chunks, result.last_max_displacement, 0, {}};
    status.energy = md.energies(&status.max_force);
    // Geometric decay of the displacement gives an estimate of the chunks left.
    std::string eta;
    const double d = result.last_max_displacement;
    const double rate = progress.rate(sys.step);
    if (opt.target_steps > 0) {
      eta = " (--steps: " + progress.toward_total(sys.step) + ")";
    } else if (opt.tolerance > 0 && previous > d && d > opt.tolerance) {
      const double left = std::ceil(std::log(d / opt.tolerance) / std::log(previous / d));
      eta = fmt::format(", ~{:.0f} chunks to the criterion", left);
      if (rate > 0) {
        const std::string when = eta_text(left * static_cast<double>(opt.snapshot_interval) / rate);
        if (!when.empty()) eta += ", " + when;
      }
    }
    previous = d;
    progress.message(fmt::format(
        "step {}, {:.0f} steps/s, max displacement {:.3e} A per {} steps, max |F| {:.3e} eV/A, "
        "E {:.6g} eV{}",
        sys.step, rate, d, opt.snapshot_interval, status.max_force, status.energy.potential(),
        eta));
    if (opt.on_chunk) opt.on_chunk(sys, status);
    if (chunk == opt.snapshot_interval && d < opt.tolerance) {
      result.criterion_met = true;
      break;
    }
    if (chunk == opt.snapshot_interval && opt.stop_below > 0 && d < opt.stop_below) {
      result.stopped_below = true;
      break;
    }
  }
  result.steps = sys.step;
  result.wall_seconds = progress.elapsed_s();
  result.energy = md.energies(&result.max_force);
  return result;
}

StateReport report_state(const System& sys) {
  StateReport r;
  r.force.resize(sys.state.x.size());
  EvalOptions opt;
  opt.virial = true;
  opt.per_atom_energy = true;
  r.eval = evaluate_reference(sys, r.force, opt);
  r.stress = stress_per_atom(sys, r.eval.virial);
  r.kinetic = kinetic_energy(sys);
  return r;
}

std::string format_state_dump(const System& sys, const StateReport& r) {
  io::DumpFrame frame;
  frame.timestep = sys.step;
  const Model& m = sys.model;
  frame.box.lo = m.box.lo;
  frame.box.hi = m.box.hi;
  if (!m.box.periodic_xy) {
    frame.box.flags = {"mm", "mm", "mm"};
    for (const Vec3& p : sys.state.x) {
      frame.box.lo = {std::min(frame.box.lo.x, p.x), std::min(frame.box.lo.y, p.y),
                      std::min(frame.box.lo.z, p.z)};
      frame.box.hi = {std::max(frame.box.hi.x, p.x), std::max(frame.box.hi.y, p.y),
                      std::max(frame.box.hi.z, p.z)};
    }
  } else {
    frame.box.flags = {"pp", "pp", "mm"};
    for (const Vec3& p : sys.state.x) {
      frame.box.lo.z = std::min(frame.box.lo.z, p.z);
      frame.box.hi.z = std::max(frame.box.hi.z, p.z);
    }
  }
  frame.columns = {"type", "x",   "y",   "z",   "fx",  "fy",  "fz",
                   "pe",   "sxx", "syy", "szz", "sxy", "sxz", "syz"};
  const std::size_t n = sys.state.x.size(), nc = frame.columns.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return sys.ids[a] < sys.ids[b]; });
  frame.ids.reserve(n);
  frame.values.reserve(n * nc);
  for (std::size_t i : order) {
    frame.ids.push_back(sys.ids[i]);
    const Vec3 x = m.box.wrap(sys.state.x[i]);
    const Vec3& f = r.force[i];
    for (double v : {1.0, x.x, x.y, x.z, f.x, f.y, f.z, r.eval.pe[i]}) frame.values.push_back(v);
    for (double v : r.stress[i]) frame.values.push_back(v);
  }
  std::string out;
  io::append_dump_frame(out, frame);
  return out;
}

}  // namespace delam::coarse
