#include "delam/coarse/dynamics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "delam/common/error.hpp"
#include "delam/common/units.hpp"

namespace delam::coarse {

DampedDynamics::DampedDynamics(System& sys) : sys_(sys) {}

void DampedDynamics::compute_forces() {
  try {
    evaluate_reference(sys_, sys_.state.f, EvalOptions{});
  } catch (const Error& e) {
    throw Error(fmt::format("step {}: {}", sys_.step, e.what()));
  }
}

void DampedDynamics::run(std::int64_t n) {
  State& s = sys_.state;
  const std::size_t count = s.x.size();
  const double dt = sys_.model.timestep;
  const double dtfm = 0.5 * dt * metal::ftm2v / sys_.model.mass;
  compute_forces();
  for (std::int64_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < count; ++i) {
      s.v[i] += dtfm * s.f[i];
      s.x[i] += dt * s.v[i];
    }
    ++sys_.step;
    compute_forces();
    for (std::size_t i = 0; i < count; ++i) s.v[i] += dtfm * s.f[i];
    if ((sys_.step & 1023) == 0) {
      if (auto bad = first_non_finite(s.x); bad >= 0)
        throw Error(fmt::format("step {}: particle {} has a non-finite position (the run exploded)",
                                sys_.step, sys_.ids[static_cast<std::size_t>(bad)]));
    }
  }
  if (auto bad = first_non_finite(s.x); bad >= 0)
    throw Error(fmt::format("step {}: particle {} has a non-finite position (the run exploded)",
                            sys_.step, sys_.ids[static_cast<std::size_t>(bad)]));
}

Energies DampedDynamics::energies(double* max_force) const {
  std::vector<Vec3> f(sys_.state.x.size());
  EvalOptions opt;
  opt.damping = false;
  Energies e = evaluate_reference(sys_, f, opt).energy;
  if (max_force) {
    double m = 0;
    for (const Vec3& fi : f) m = std::max(m, dot(fi, fi));
    *max_force = std::sqrt(m);
  }
  return e;
}

double max_displacement(std::span<const Vec3> x, std::span<const Vec3> y) {
  double m = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 d = x[i] - y[i];
    m = std::max(m, dot(d, d));
  }
  return std::sqrt(m);
}

std::int64_t first_non_finite(std::span<const Vec3> x) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i].x) || !std::isfinite(x[i].y) || !std::isfinite(x[i].z))
      return static_cast<std::int64_t>(i);
  return -1;
}

}  // namespace delam::coarse
