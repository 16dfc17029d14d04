#include "delam/coarse/terms/bond_harmonic.hpp"

namespace delam::coarse {

double compute_bonds(const BondHarmonic& p, std::span<const Bond> bonds, const SimBox& box,
                     std::span<const Vec3> x, const Accumulators& acc) {
  const bool virial = !acc.virial.empty(), per_atom = !acc.energy.empty();
  double energy = 0;
  for (const Bond& b : bonds) {
    const Vec3 del = box.delta(x[b.i], x[b.j]);
    const double r = norm(del);
    const double dr = r - p.r0;
    const double rk = p.k * dr;
    const double fbond = r > 0 ? -2.0 * rk / r : 0.0;
    const double e = rk * dr;
    energy += e;
    const Vec3 f = fbond * del;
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
      acc.energy[b.i] += 0.5 * e;
      acc.energy[b.j] += 0.5 * e;
    }
  }
  return energy;
}

}  // namespace delam::coarse
