#pragma once
// Evaluators of the external terms acting on single particles (the LAMMPS fixes of the paper's
// deck): the physics of one particle, no loop, no storage, no tally. None of them contributes
// to the per-particle stress (stress/atom counts bonds and impropers only).
#include <algorithm>
#include <cmath>
#include <vector>

#include "delam/common/vec3.hpp"

namespace delam::coarse {

/// z force (eV/A) and energy (eV) of a term that depends on the height z only.
struct PlaneForce {
  double fz;
  double energy;
};

/// Force (eV/A) and energy (eV) on one particle.
struct ParticleForce {
  Vec3 f;
  double energy;
};

/// Substrate plane z = 0 (fix wall/region harmonic on a plane): E = eps (r_c - z)^2 for
/// 0 < z < r_c, F_z = 2 eps (r_c - z). eps in eV/A^2, r_c in A. A particle at or below z = 0
/// is an error, as in LAMMPS ("Particle outside surface of region"); the drivers check it.
struct SubstrateWall {
  double epsilon = 0;
  double cutoff = 0;
};
/// Branch-free (max), so that SIMD loops can call it; zero at and beyond the cutoff.
[[gnu::always_inline]] inline PlaneForce evaluate(const SubstrateWall& p, double z) {
  const double dr = std::max(p.cutoff - z, 0.0);
  return {2 * p.epsilon * dr, p.epsilon * dr * dr};
}

/// Nanoparticle (fix indent sphere, side out, units box): E = K/3 (R - r)^3 for r < R,
/// F = K (R - r)^2 along (x - c)/r; r = |x - c| with the in-plane minimum image. K in eV/A^3.
struct SphereIndenter {
  Vec3 center;  ///< A (z = R: resting on the substrate)
  double radius = 0;
  double k = 0;
};
/// d = x - c (A, minimum image applied); zero force and energy for r >= R.
[[gnu::always_inline]] inline ParticleForce evaluate(const SphereIndenter& s, const Vec3& d) {
  const double r2 = dot(d, d);
  if (r2 >= s.radius * s.radius) return {{}, 0.0};
  const double r = std::sqrt(r2);
  const double dr = r - s.radius;  // < 0 inside
  const double fmag = s.k * dr * dr;
  return {(fmag / r) * d, -(s.k / 3 * dr * dr * dr)};
}

/// Constant force F on the members (fix addforce): E = -F . x (unwrapped), eV; F in eV/A.
/// The nuclei (F_z = +f on their members).
struct ConstantForce {
  Vec3 force;
  std::vector<int> members;  ///< particle indices
};
/// x: unwrapped position, A.
[[gnu::always_inline]] inline ParticleForce evaluate(const ConstantForce& p, const Vec3& x) {
  return {p.force, -dot(p.force, x)};
}

/// Edge friction (fix spring/self K xy): E = K/2 ((x - x0)^2 + (y - y0)^2), F = -K (dx, dy, 0)
/// on the members, anchored at their initial positions. K in eV/A^2.
struct EdgeSprings {
  double k = 0;
  std::vector<int> members;
  std::vector<Vec3> anchors;  ///< one per member, A
};
/// dx, dy: in-plane displacement from the anchor, A.
[[gnu::always_inline]] inline ParticleForce evaluate(const EdgeSprings& p, double dx, double dy) {
  return {{-p.k * dx, -p.k * dy, 0.0}, 0.5 * p.k * (dx * dx + dy * dy)};
}

/// Viscous damping (fix viscous): F = -gamma v, gamma in eV ps/A^2, v in A/ps. No energy; the
/// integrator applies it (DampedDynamics).

}  // namespace delam::coarse
