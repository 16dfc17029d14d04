#include "delam/coarse/reference_driver.hpp"

#include <fmt/format.h>

#include "delam/common/error.hpp"

namespace delam::coarse {

double compute_bonds(const BondHarmonic& p, std::span<const Bond> bonds, const SimBox& box,
                     std::span<const Vec3> x, const Accumulators& acc) {
  const bool virial = !acc.virial.empty(), per_atom = !acc.energy.empty();
  double energy = 0;
  for (const Bond& b : bonds) {
    const Vec3 del = box.delta(x[b.i], x[b.j]);
    const BondForce r = evaluate(p, del);
    energy += r.energy;
    const Vec3 f = r.fscale * del;
    acc.force[b.i] += f;
    acc.force[b.j] -= f;
    if (virial) {
      const Virial w{0.5 * del.x * f.x, 0.5 * del.y * f.y, 0.5 * del.z * f.z,
                     0.5 * del.x * f.y, 0.5 * del.x * f.z, 0.5 * del.y * f.z};
      for (int c = 0; c < 6; ++c) {
        acc.virial[b.i][c] += w[c];
        acc.virial[b.j][c] += w[c];
      }
    }
    if (per_atom) {
      acc.energy[b.i] += 0.5 * r.energy;
      acc.energy[b.j] += 0.5 * r.energy;
    }
  }
  return energy;
}

double compute_impropers(const ImproperHarmonic& p, std::span<const Quad> quads, const SimBox& box,
                         std::span<const Vec3> x, const Accumulators& acc) {
  const bool virial = !acc.virial.empty(), per_atom = !acc.energy.empty();
  double energy = 0;
  for (const Quad& q : quads) {
    const Vec3 u = box.delta(x[q.i], x[q.j]);
    const Vec3 w = box.delta(x[q.k], x[q.j]);
    const Vec3 t = box.delta(x[q.l], x[q.k]);
    const QuadForce r = evaluate(p, u, w, t);
    energy += r.energy;
    acc.force[q.i] += r.fi;
    acc.force[q.j] += r.fj;
    acc.force[q.k] += r.fk;
    acc.force[q.l] += r.fl;
    if (virial) {
      const Vec3 tw = t + w;
      const Virial v{0.25 * (u.x * r.fi.x + w.x * r.fk.x + tw.x * r.fl.x),
                     0.25 * (u.y * r.fi.y + w.y * r.fk.y + tw.y * r.fl.y),
                     0.25 * (u.z * r.fi.z + w.z * r.fk.z + tw.z * r.fl.z),
                     0.25 * (u.x * r.fi.y + w.x * r.fk.y + tw.x * r.fl.y),
                     0.25 * (u.x * r.fi.z + w.x * r.fk.z + tw.x * r.fl.z),
                     0.25 * (u.y * r.fi.z + w.y * r.fk.z + tw.y * r.fl.z)};
      for (int idx : {q.i, q.j, q.k, q.l})
        for (int c = 0; c < 6; ++c) acc.virial[idx][c] += v[c];
    }
    if (per_atom)
      for (int idx : {q.i, q.j, q.k, q.l}) acc.energy[idx] += 0.25 * r.energy;
  }
  return energy;
}

namespace {

/// A term of the height z on every particle.
template <class Plane>
double plane_term(const Plane& p, std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const PlaneForce r = evaluate(p, x[i].z);
    f[i].z += r.fz;
    energy += r.energy;
  }
  return energy;
}

}  // namespace

double compute_wall(const SubstrateWall& p, std::span<const Vec3> x, std::span<Vec3> f) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i].z > 0))
      throw Error(fmt::format("particle {} is at or below the substrate plane (z = {:.6g} A)",
                              i + 1, x[i].z));
  return plane_term(p, x, f);
}

double compute_adhesion(const Adhesion& p, std::span<const Vec3> x, std::span<Vec3> f) {
  if (p.kind == scenario::AdhesionKind::lj) return plane_term(p.lj, x, f);
  return plane_term(p.constant, x, f);
}

double compute_indenters(std::span<const SphereIndenter> spheres, const SimBox& box,
                         std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  for (const SphereIndenter& s : spheres)
    for (std::size_t i = 0; i < x.size(); ++i) {
      const ParticleForce r = evaluate(s, box.delta(x[i], s.center));
      f[i] += r.f;
      energy += r.energy;
    }
  return energy;
}

double compute_constant_force(const ConstantForce& p, std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  for (int i : p.members) {
    const ParticleForce r = evaluate(p, x[i]);
    energy += r.energy;
    f[i] += r.f;
  }
  return energy;
}

double compute_edge_springs(const EdgeSprings& p, std::span<const Vec3> x, std::span<Vec3> f) {
  double energy = 0;
  for (std::size_t m = 0; m < p.members.size(); ++m) {
    const int i = p.members[m];
    const ParticleForce r = evaluate(p, x[i].x - p.anchors[m].x, x[i].y - p.anchors[m].y);
    f[i] += r.f;
    energy += r.energy;
  }
  return energy;
}

}  // namespace delam::coarse
