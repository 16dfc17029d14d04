#include "delam/coarse/terms/external.hpp"

#include <fmt/format.h>

#include <cmath>

#include "delam/common/error.hpp"

namespace delam::coarse {

double compute_wall(const SubstrateWall& p, std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double z = x[i].z;
    if (!(z > 0))
      throw Error(
          fmt::format("particle {} is at or below the substrate plane (z = {:.6g} A)", i + 1, z));
    if (z >= p.cutoff) continue;
    const double dr = p.cutoff - z;
    f[i].z += 2 * p.epsilon * dr;
    energy += p.epsilon * dr * dr;
  }
  return energy;
}

double compute_indenters(std::span<const SphereIndenter> spheres, const SimBox& box,
                         std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  for (const SphereIndenter& s : spheres) {
    const double r2max = s.radius * s.radius;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vec3 d = box.delta(x[i], s.center);
      const double r2 = dot(d, d);
      if (r2 >= r2max) continue;
      const double r = std::sqrt(r2);
      const double dr = r - s.radius;  // < 0 inside
      const double fmag = s.k * dr * dr;
      f[i] += (fmag / r) * d;
      energy -= s.k / 3 * dr * dr * dr;
    }
  }
  return energy;
}

double compute_constant_force(const ConstantForce& p, std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  if (p.all_particles) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      energy -= dot(p.force, x[i]);
      f[i] += p.force;
    }
  } else {
    for (int i : p.members) {
      energy -= dot(p.force, x[i]);
      f[i] += p.force;
    }
  }
  return energy;
}

double compute_edge_springs(const EdgeSprings& p, std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  for (std::size_t m = 0; m < p.members.size(); ++m) {
    const int i = p.members[m];
    const double dx = x[i].x - p.anchors[m].x, dy = x[i].y - p.anchors[m].y;
    f[i].x -= p.k * dx;
    f[i].y -= p.k * dy;
    energy += 0.5 * p.k * (dx * dx + dy * dy);
  }
  return energy;
}

void apply_viscous_damping(double gamma, std::span<const Vec3> v, std::span<Vec3> f) {
  for (std::size_t i = 0; i < v.size(); ++i) f[i] -= gamma * v[i];
}

}  // namespace delam::coarse
