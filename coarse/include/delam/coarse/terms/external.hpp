#pragma once
// External terms acting on single particles (the LAMMPS fixes of the paper's deck). None of them
// contributes to the per-particle stress (stress/atom counts bonds and impropers only).
#include <span>
#include <vector>

#include "delam/coarse/box.hpp"
#include "delam/common/vec3.hpp"

namespace delam::coarse {

/// Substrate plane z = 0 (fix wall/region harmonic on a plane): E = eps (r_c - z)^2 for
/// 0 < z < r_c, F_z = 2 eps (r_c - z). eps in eV/A^2, r_c in A. A particle at or below z = 0
/// is an error, as in LAMMPS ("Particle outside surface of region").
struct SubstrateWall {
  double epsilon = 0;
  double cutoff = 0;
};
/// Returns the energy (eV); throws delam::Error naming the first particle at or below the plane.
double compute_wall(const SubstrateWall& p, std::span<const Vec3> x, std::span<Vec3> f);

/// Nanoparticle (fix indent sphere, side out, units box): E = K/3 (R - r)^3 for r < R,
/// F = K (R - r)^2 along (x - c)/r; r = |x - c| with the in-plane minimum image. K in eV/A^3.
struct SphereIndenter {
  Vec3 center;  ///< A (z = R: resting on the substrate)
  double radius = 0;
  double k = 0;
};
double compute_indenters(std::span<const SphereIndenter> spheres, const SimBox& box,
                         std::span<const Vec3> x, std::span<Vec3> f);

/// Constant force F on the members (fix addforce): E = -F . x (unwrapped), eV; F in eV/A.
/// The adhesion (F_z = -0.001 eV/A on all) and the nuclei (F_z = +f on their members).
struct ConstantForce {
  Vec3 force;
  bool all_particles = false;  ///< true: every particle (members unused)
  std::vector<int> members;    ///< particle indices
};
double compute_constant_force(const ConstantForce& p, std::span<const Vec3> x, std::span<Vec3> f);

/// Edge friction (fix spring/self K xy): E = K/2 ((x - x0)^2 + (y - y0)^2), F = -K (dx, dy, 0)
/// on the members, anchored at their initial positions. K in eV/A^2.
struct EdgeSprings {
  double k = 0;
  std::vector<int> members;
  std::vector<Vec3> anchors;  ///< one per member, A
};
double compute_edge_springs(const EdgeSprings& p, std::span<const Vec3> x, std::span<Vec3> f);

/// Viscous damping (fix viscous): F = -gamma v, gamma in eV ps/A^2, v in A/ps. No energy.
void apply_viscous_damping(double gamma, std::span<const Vec3> v, std::span<Vec3> f);

}  // namespace delam::coarse
