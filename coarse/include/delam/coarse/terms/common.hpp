#pragma once
// What every energy term writes into: forces (eV/A), and optionally the per-particle virial
// W_ab = sum r_a F_b (eV, LAMMPS order xx yy zz xy xz yz) and per-particle energy (eV).
#include <array>
#include <span>

#include "delam/common/vec3.hpp"

namespace delam::coarse {

using Virial = std::array<double, 6>;

struct Accumulators {
  std::span<Vec3> force;
  std::span<Virial> virial;  ///< empty: not accumulated
  std::span<double> energy;  ///< empty: not accumulated
};

}  // namespace delam::coarse
