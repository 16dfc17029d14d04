#pragma once
// FIRE 2.0 minimization (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)): the nearest
// low-energy equilibrium reached from a state by inertial descent. This answers a different
// question than the paper's damped protocol (which can stop in another state): see README.
#include <cstdint>
#include <functional>
#include <vector>

#include "delam/coarse/model.hpp"

namespace delam::coarse {

/// FIRE's full state between iterations (for checkpoints: resuming continues bit for bit).
struct FireState {
  std::int64_t iteration = 0;
  double dt = 0, alpha = 0;
  int positive = 0, negative = 0;
  std::vector<Vec3> x, v;
};

struct FireOptions {
  double force_tolerance = 1e-6;  ///< stop when max |F| < this, eV/A
  std::int64_t max_iterations = 2000000;
  double dt_start = 0;          ///< ps; 0: the model's timestep
  double dt_max_factor = 10;    ///< dt_max = factor * dt_start (LAMMPS tmax)
  double dt_min_factor = 0.02;  ///< dt_min = factor * dt_start (LAMMPS tmin)
  int delay_steps = 20;         ///< N_delay
  double dt_grow = 1.1, dt_shrink = 0.5;
  double alpha_start = 0.25, alpha_shrink = 0.99;
  int max_uphill = 2000;  ///< stop after this many consecutive P < 0 steps
  int threads = 1;
  bool quiet = false;
  std::int64_t progress_total = 0;  ///< --steps N: progress lines count toward N (0: open-ended)
  /// Called every checkpoint_every iterations with the state (0: never).
  std::int64_t checkpoint_every = 0;
  std::function<void(const FireState&)> on_checkpoint;
  const FireState* resume = nullptr;  ///< continue from this state instead of the system's
};

struct FireResult {
  std::int64_t iterations = 0;
  bool converged = false;
  double max_force = 0;  ///< eV/A
  double wall_seconds = 0;
  Energies energy;
};

/// Minimize the system's potential energy from its current positions (velocities are reset).
/// Semi-implicit Euler with FIRE 2.0 mixing, adaptive dt, half-step back on P = F.v <= 0.
FireResult minimize_fire(System& sys, const FireOptions& options);

}  // namespace delam::coarse
