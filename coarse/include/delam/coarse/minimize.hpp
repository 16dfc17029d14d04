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
  double force_tolerance = 1e-6;      ///< stop when max |F| < this, eV/A
  std::int64_t max_iterations = 2000000;
  double dt_start = 0;                ///< ps; 0: the model's timestep
  double dt_max_factor = 10;          ///< dt_max = factor * dt_start (LAMMPS tmax)
  double dt_min_factor = 0.02;        ///< dt_min = factor * dt_start (LAMMPS tmin)
  int delay_steps = 20;               ///< N_delay
  double dt_grow = 1.1, dt_shrink = 0.5;
  double alpha_start = 0.25, alpha_shrink = 0.99;
  int max_uphill = 2000;              ///< stop after this many consecutive P < 0 steps
  int threads = 1;
  bool quiet = false;
  /// Called every checkpoint_every iterations with the state (0: never).
  std::int64_t checkpoint_every = 0;
  std::function<void(const FireState&)> on_checkpoint;
  const FireState* resume = nullptr;  ///< continue from this state instead of the system's
};

struct FireResult {
  std::int64_t iterations = 0;
  bool converged = false;
  double max_force = 0;   ///< eV/A
  double wall_seconds = 0;
  Energies energy;
};

/// Minimize the system's potential energy from its current positions (velocities are reset).
/// Semi-implicit Euler with FIRE 2.0 mixing, adaptive dt, half-step back on P = F.v <= 0.
FireResult minimize_fire(System& sys, const FireOptions& options);

struct LbfgsOptions {
  double force_tolerance = 1e-6;   ///< stop when max |F| < this, eV/A
  std::int64_t max_iterations = 200000;
  int memory = 8;                  ///< correction pairs kept (memory: 2 x memory x 3N doubles)
  double max_move = 0.2;           ///< largest particle displacement per iteration, A
  int threads = 1;
  bool quiet = false;
};

struct LbfgsResult {
  std::int64_t iterations = 0, force_evaluations = 0;
  bool converged = false;
  double max_force = 0;  ///< eV/A
  Energies energy;
};

struct NewtonOptions {
  double force_tolerance = 1e-6;  ///< stop when max |F| < this, eV/A
  int max_iterations = 50;
  double max_move = 1.0;          ///< largest particle displacement per Newton step, A
  double fd_step = 1e-5;          ///< central-difference step for the Jacobian, A
  int threads = 1;
  bool quiet = false;
};

struct NewtonResult {
  int iterations = 0;
  std::int64_t force_evaluations = 0;
  bool converged = false;
  double max_force = 0;  ///< eV/A
  Energies energy;
};

/// Newton's method on F(x) = 0 from the current positions: the Jacobian dF/dx (3N x 3N, sparse)
/// by central differences, with particles coloured so that those sharing no term are perturbed
/// together (a few dozen colours x 3 x 2 force evaluations), solved by sparse LU; steps are
/// capped at max_move per particle and backtracked on |F|. Uses only forces, so it serves the
/// `lammps` kernel exactly; converges to the equilibrium nearest a start already close to one.
NewtonResult relax_newton(System& sys, const NewtonOptions& options);

/// Drive the forces to zero from the current positions with L-BFGS directions and a force-only
/// line search (secant on F . d = 0, as LAMMPS' `linesearch forcezero`): it needs no energy,
/// so it serves the `lammps` bending kernel, whose force is not exactly -grad E near flat.
/// Steps are capped at max_move per particle. Finds the equilibrium nearest the start; the fast
/// integrator starts it where the damped trajectory is already creeping toward one.
LbfgsResult relax_lbfgs(System& sys, const LbfgsOptions& options);

}  // namespace delam::coarse
