#include "delam/coarse/minimize.hpp"

#include <fmt/format.h>

#include <cmath>
#include <deque>
#include <vector>

#include "delam/coarse/force_field.hpp"
#include "delam/common/error.hpp"
#include "delam/common/progress.hpp"
#include "delam/common/units.hpp"

namespace delam::coarse {

FireResult minimize_fire(System& sys, const FireOptions& o) {
  const std::size_t n = sys.state.x.size();
  const std::unique_ptr<ForceField> field = make_force_field(sys, o.threads);
  SoA x = to_soa(sys.state.x), v, f;
  v.resize(n);
  v.fill(0.0);
  f.resize(n);
  auto forces = [&]() -> Energies { return field->compute(x, f); };
  auto max_force = [&] {
    double m = 0;
    for (std::size_t i = 0; i < n; ++i)
      m = std::max(m, f.x[i] * f.x[i] + f.y[i] * f.y[i] + f.z[i] * f.z[i]);
    return std::sqrt(m);
  };

  const double dt0 = o.dt_start > 0 ? o.dt_start : sys.model.timestep;
  const double dtmax = o.dt_max_factor * dt0, dtmin = o.dt_min_factor * dt0;
  const double inv_m = metal::ftm2v / sys.model.mass;  // (eV/A) / (g/mol) -> A/ps^2
  double dt = dt0, alpha = o.alpha_start;
  int positive = 0, negative = 0;
  std::int64_t it = 0;
  if (o.resume) {
    it = o.resume->iteration;
    dt = o.resume->dt;
    alpha = o.resume->alpha;
    positive = o.resume->positive;
    negative = o.resume->negative;
    x = to_soa(o.resume->x);
    v = to_soa(o.resume->v);
  }
  Progress progress("coarse fire", o.progress_total, 2.0, o.quiet, it);

  FireResult r;
  Energies e;
  try {
    e = forces();
  } catch (const Error& err) {
    throw Error(fmt::format("fire iteration 0: {}", err.what()));
  }
  r.max_force = max_force();
  for (; it < o.max_iterations && r.max_force >= o.force_tolerance; ++it) {
    if (o.on_checkpoint && o.checkpoint_every > 0 && it > 0 && it % o.checkpoint_every == 0) {
      FireState st{it, dt, alpha, positive, negative, std::vector<Vec3>(n), std::vector<Vec3>(n)};
      from_soa(x, st.x);
      from_soa(v, st.v);
      o.on_checkpoint(st);
    }
    double power = 0, vv = 0, ff = 0;
    for (std::size_t i = 0; i < n; ++i) {
      power += f.x[i] * v.x[i] + f.y[i] * v.y[i] + f.z[i] * v.z[i];
      vv += v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
      ff += f.x[i] * f.x[i] + f.y[i] * f.y[i] + f.z[i] * f.z[i];
    }
    if (power > 0) {
      ++positive;
      negative = 0;
      if (positive > o.delay_steps) {
        dt = std::min(dt * o.dt_grow, dtmax);
        alpha *= o.alpha_shrink;
      }
    } else {
      positive = 0;
      if (++negative > o.max_uphill) break;
      if (it >= o.delay_steps) {
        dt = std::max(dt * o.dt_shrink, dtmin);
        alpha = o.alpha_start;
      }
      // Half a step back, and stop (FIRE 2.0 "halfstepback").
      for (std::size_t i = 0; i < n; ++i) {
        x.x[i] -= 0.5 * dt * v.x[i];
        x.y[i] -= 0.5 * dt * v.y[i];
        x.z[i] -= 0.5 * dt * v.z[i];
      }
      v.fill(0.0);
      vv = 0;
    }
    // Semi-implicit Euler, then mixing with the new velocity (FIRE 2.0 order).
    for (std::size_t i = 0; i < n; ++i) {
      v.x[i] += dt * inv_m * f.x[i];
      v.y[i] += dt * inv_m * f.y[i];
      v.z[i] += dt * inv_m * f.z[i];
    }
    vv = 0;
    for (std::size_t i = 0; i < n; ++i) vv += v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
    const double scale = ff > 0 ? alpha * std::sqrt(vv / ff) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      v.x[i] = (1 - alpha) * v.x[i] + scale * f.x[i];
      v.y[i] = (1 - alpha) * v.y[i] + scale * f.y[i];
      v.z[i] = (1 - alpha) * v.z[i] + scale * f.z[i];
      x.x[i] += dt * v.x[i];
      x.y[i] += dt * v.y[i];
      x.z[i] += dt * v.z[i];
    }
    try {
      e = forces();
    } catch (const Error& err) {
      throw Error(fmt::format("fire iteration {}: {}", it + 1, err.what()));
    }
    r.max_force = max_force();
    if (!std::isfinite(r.max_force))
      throw Error(fmt::format("fire iteration {}: non-finite forces", it + 1));
    progress.update(it + 1, r.max_force, "max |F| (eV/A)");
  }
  r.iterations = it;
  r.converged = r.max_force < o.force_tolerance;
  r.energy = e;
  r.wall_seconds = progress.elapsed_s();
  from_soa(x, sys.state.x);
  for (Vec3& vi : sys.state.v) vi = {};
  from_soa(f, sys.state.f);
  return r;
}

}  // namespace delam::coarse
