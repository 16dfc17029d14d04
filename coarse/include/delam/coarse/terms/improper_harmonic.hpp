#pragma once
#include <span>

#include "delam/coarse/box.hpp"
#include "delam/coarse/terms/common.hpp"
#include "delam/coarse/topology.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// Bending (LAMMPS improper_style harmonic): E = k (chi - chi0)^2 per quadruplet (I, J, K, L).
/// chi is the angle LAMMPS computes: with u = x_I - x_J, w = x_K - x_J, t = x_L - x_K,
///   c = (c1 c2 + c0) / sqrt((1 - c1^2)(1 - c2^2)),  c0 = cos(u, t), c1 = cos(u, w),
///   c2 = -cos(t, w),  chi = acos(c)
/// which equals the unsigned dihedral angle I-J-K-L (flat sheet: chi = pi).
/// k in eV/rad^2 (the paper's k_b = n^3 k_b*), chi0 in rad (pi for the sheet).
/// Kernels: `lammps` clamps 1 - c1^2, 1 - c2^2 and sin(chi) at 0.001 exactly as LAMMPS does, so
/// its force is not -grad E within |chi - pi| < 0.001 rad; `exact` uses the signed dihedral phi
/// (chi = |phi|) and its analytic gradient, so F = -grad E everywhere off degenerate triangles.
struct ImproperHarmonic {
  double k = 0;
  double chi0 = 3.14159265358979323846;
  scenario::BendingKernel kernel = scenario::BendingKernel::lammps;
};

/// Adds forces to acc.force and returns the total energy (eV). Virial per quadruplet:
/// u f_I + w f_K + (t + w) f_L (= sum_k x_k f_k), a quarter to each of the four; energy likewise.
double compute_impropers(const ImproperHarmonic& p, std::span<const Quad> quads, const SimBox& box,
                         std::span<const Vec3> x, const Accumulators& acc);

/// chi of one quadruplet (rad), as the chosen kernel defines it.
double improper_angle(const ImproperHarmonic& p, const Vec3& xi, const Vec3& xj, const Vec3& xk,
                      const Vec3& xl);

}  // namespace delam::coarse
