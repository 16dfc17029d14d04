#pragma once
// Evaluator of the stretching term: the physics of one bond, nothing else (no loop, no storage,
// no tally). The reference driver (reference_forces.cpp) and the lattice kernel
// (lattice_kernel.cpp) both call it; docs/adding-a-term.md explains the pattern.
#include "delam/common/vec3.hpp"

namespace delam::coarse {

/// Stretching (LAMMPS bond_style harmonic): E = k (r - r0)^2 per bond, r = |x_i - x_j|.
/// k in eV/A^2 (the paper's k_s = n k_s*), r0 in A.
struct BondHarmonic {
  double k = 0;
  double r0 = 0;
};

/// One bond: force on i = fscale * del (eV/A; j gets the opposite), energy (eV).
struct BondForce {
  double fscale;  ///< eV/A^2: -dE/dr / r
  double energy;
};

/// The bond with separation del = x_i - x_j (A, minimum image already applied):
/// fscale = -2 k (r - r0) / r (0 at r = 0), E = k (r - r0)^2.
[[gnu::always_inline]] inline BondForce evaluate(const BondHarmonic& p, const Vec3& del) {
  const double r = std::sqrt(del.x * del.x + del.y * del.y + del.z * del.z);
  const double dr = r - p.r0;
  const double rk = p.k * dr;
  return {r > 0 ? -2.0 * rk / r : 0.0, rk * dr};
}

}  // namespace delam::coarse
