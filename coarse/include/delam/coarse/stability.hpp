#pragma once
// Timestep stability of the damped velocity-Verlet integration.
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// Largest angular frequency of the flat sheet, rad/ps: sqrt(lambda_max(H) ftm2v / m), with H the
/// Hessian (eV/A^2) of stretching + bending (exact kernel: the LAMMPS kernel is softer near
/// flat) + the substrate wall, found by power iteration on a periodic 8 x 8 patch with the
/// scenario's layers and parameters. Velocity Verlet is stable for omega_max dt < 2.
double max_angular_frequency(const scenario::Scenario& s);

/// What bounds the time step: the largest Hessian eigenvalues (eV/A^2) of the flat sheet's bonds
/// and bending (power iteration as above), of the substrate wall (2 eps) and of the lj adhesion's
/// well (57.1 eps / sigma^2), all per particle after the coarsening (derive_constants), and
/// omega_max = sqrt(sum ftm2v / m) (rad/ps) with the step dt (ps) the model runs with.
struct StepBound {
  double lambda_sheet = 0, lambda_wall = 0, lambda_adhesion = 0;
  double omega_max = 0;       ///< rad/ps
  double timestep = 0;        ///< ps
  const char* dominant = "";  ///< which of the three is largest
};
StepBound step_bound(const scenario::Scenario& s);

/// Throws delam::InputError naming coarse.mass (and the smallest stable mass) when
/// omega_max * timestep >= 2.
void check_timestep_stability(const scenario::Scenario& s);

}  // namespace delam::coarse
