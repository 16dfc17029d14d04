#pragma once
#include <span>

#include "delam/coarse/box.hpp"
#include "delam/coarse/terms/common.hpp"
#include "delam/coarse/topology.hpp"

namespace delam::coarse {

/// Stretching (LAMMPS bond_style harmonic): E = k (r - r0)^2 per bond, r = |x_j - x_i|.
/// k in eV/A^2 (the paper's k_s = n k_s*), r0 in A.
struct BondHarmonic {
  double k = 0;
  double r0 = 0;
};

/// Adds the force of every bond to acc.force (size N) and returns the total energy (eV).
/// Virial per bond: del_a del_b fbond (del = x_i - x_j, fbond = -2 k (r - r0) / r), half to each
/// end; energy: half to each end (LAMMPS ev_tally with newton_bond on).
double compute_bonds(const BondHarmonic& p, std::span<const Bond> bonds, const SimBox& box,
                     std::span<const Vec3> x, const Accumulators& acc);

}  // namespace delam::coarse
