#include "delam/coarse/dynamics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "delam/common/error.hpp"
#include "delam/common/units.hpp"

namespace delam::coarse {

DampedDynamics::DampedDynamics(System& sys, int threads)
    : sys_(sys), forces_(make_force_field(sys, threads)) {}

DampedDynamics::~DampedDynamics() = default;

void DampedDynamics::run(std::int64_t n) {
  State& st = sys_.state;
  const std::size_t count = st.x.size();
  const auto ncount = static_cast<std::int64_t>(count);
  const double dt = sys_.model.timestep, gamma = sys_.model.damping;
  const double dtfm = 0.5 * dt * metal::ftm2v / sys_.model.mass;
  SoA x = to_soa(st.x), v = to_soa(st.v), f;
  f.resize(count);
  double* xs[3] = {x.x.data(), x.y.data(), x.z.data()};
  double* vs[3] = {v.x.data(), v.y.data(), v.z.data()};
  double* fs[3] = {f.x.data(), f.y.data(), f.z.data()};
  const int threads = forces_->threads();
  // f = F(x) (eV/A); LAMMPS adds -gamma v in post_force, fused below into the kick loops.
  auto forces = [&] {
    try {
      forces_->compute(x, f);
    } catch (const Error& e) {
      throw Error(fmt::format("step {}: {}", sys_.step, e.what()));
    }
  };
  auto check_finite = [&] {
    if (auto bad = first_non_finite(st.x); bad >= 0)
      throw Error(fmt::format("step {}: particle {} has a non-finite position (the run exploded)",
                              sys_.step, sys_.ids[static_cast<std::size_t>(bad)]));
  };
  // Setup (LAMMPS `run`): f = F(x) - gamma v at the current velocity.
  forces();
  for (int d = 0; d < 3; ++d)
    for (std::int64_t i = 0; i < ncount; ++i) fs[d][i] -= gamma * vs[d][i];
  for (std::int64_t k = 0; k < n; ++k) {
    // First half kick and drift (fix nve initial_integrate).
#pragma omp parallel for simd num_threads(threads) if (threads > 1) schedule(static)
    for (std::int64_t i = 0; i < ncount; ++i)
      for (int d = 0; d < 3; ++d) {
        vs[d][i] += dtfm * fs[d][i];
        xs[d][i] += dt * vs[d][i];
      }
    ++sys_.step;
    forces();
    // Damping at the half-step velocity (fix viscous post_force), second half kick.
#pragma omp parallel for simd num_threads(threads) if (threads > 1) schedule(static)
    for (std::int64_t i = 0; i < ncount; ++i)
      for (int d = 0; d < 3; ++d) {
        fs[d][i] -= gamma * vs[d][i];
        vs[d][i] += dtfm * fs[d][i];
      }
    if ((sys_.step & 1023) == 0) {
      if (on_block) on_block(sys_.step);
      from_soa(x, st.x);
      check_finite();
    }
  }
  from_soa(x, st.x);
  from_soa(v, st.v);
  from_soa(f, st.f);
  check_finite();
}

Energies DampedDynamics::energies(double* max_force) const {
  const SoA x = to_soa(sys_.state.x);
  SoA f;
  f.resize(x.size());
  const Energies e = forces_->compute(x, f);
  if (max_force) {
    double m = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      m = std::max(m, f.x[i] * f.x[i] + f.y[i] * f.y[i] + f.z[i] * f.z[i]);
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
