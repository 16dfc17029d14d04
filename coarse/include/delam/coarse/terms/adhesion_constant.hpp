#pragma once
// Evaluator of the paper's adhesion: a constant force on every particle (no loop, no storage).
#include "delam/coarse/terms/external.hpp"

namespace delam::coarse {

/// fix addforce 0 0 F_z on all particles: E = -F_z z (unwrapped z), eV; F_z in eV/A (the
/// paper's -0.001 eV/A, downward). Has no finite work of adhesion (E falls without bound).
struct ConstantAdhesion {
  double force_z = 0;
};
[[gnu::always_inline]] inline PlaneForce evaluate(const ConstantAdhesion& p, double z) {
  return {p.force_z, -(p.force_z * z)};
}

}  // namespace delam::coarse
