#pragma once
// Evaluator of the lj adhesion (`[coarse] adhesion = "lj"`): a 12-6 wall on each CG particle,
// model A's wall summed over the carbon atoms one particle stands for (no loop, no storage).
#include <cmath>

#include "delam/coarse/terms/external.hpp"

namespace delam::coarse {

/// LAMMPS fix wall/lj126 on the plane z = 0: for 0 < z < r_c,
///   E(z) = 4 eps [(sigma/z)^12 - (sigma/z)^6] - E_c,  E_c = 4 eps [(sigma/r_c)^12 - (sigma/r_c)^6]
///   F_z = -dE/dz = 24 eps [2 (sigma/z)^12 - (sigma/z)^6] / z
/// and 0 beyond r_c. eps in eV (per CG particle), sigma and r_c in A. Minimum at 2^(1/6) sigma.
struct LjWall126 {
  double epsilon = 0;
  double sigma = 0;
  double cutoff = 0;
  double offset = 0;  ///< E_c, eV (set by make)

  static LjWall126 make(double epsilon, double sigma, double cutoff) {
    const double sc2 = (sigma / cutoff) * (sigma / cutoff), sc6 = sc2 * sc2 * sc2;
    return {epsilon, sigma, cutoff, 4 * epsilon * sc6 * (sc6 - 1)};
  }
};

/// Branch-free (a select), so that SIMD loops can call it; z > 0 (the drivers check it).
[[gnu::always_inline]] inline PlaneForce evaluate(const LjWall126& p, double z) {
  const double inv = 1 / z;
  const double s2 = (p.sigma * inv) * (p.sigma * inv), s6 = s2 * s2 * s2;
  const bool inside = z < p.cutoff;
  const double fz = 24 * p.epsilon * s6 * (2 * s6 - 1) * inv;
  const double e = 4 * p.epsilon * s6 * (s6 - 1) - p.offset;
  return {inside ? fz : 0.0, inside ? e : 0.0};
}

}  // namespace delam::coarse
