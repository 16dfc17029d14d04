#include "particle_field.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>

namespace delam::scenario {
namespace {

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace

void place_particle_field(TomlTable& table, const ParticleField& field, const SheetLattice& lat,
                          std::vector<Particle>& particles) {
  double sx = lat.size_x() / 10, sy = lat.size_y() / 10;  // nm
  auto wanted = static_cast<std::int64_t>(std::llround(field.density_per_um2 * sx * sy * 1e-6));
  double r = field.diameter_nm / 2;
  double inset = lat.periodic ? 0.0 : r + field.margin_nm;
  double wx = sx - 2 * inset, wy = sy - 2 * inset;
  if (wanted > 0 && (wx <= 0 || wy <= 0))
    table.fail("diameter_nm", "particles (with margin_nm) do not fit on the sheet");
  auto separation = [&](const Particle& a, const Particle& b) {
    double dx = a.center_nm.x - b.center_nm.x, dy = a.center_nm.y - b.center_nm.y;
    if (lat.periodic) {
      dx -= sx * std::round(dx / sx);
      dy -= sy * std::round(dy / sy);
    }
    return std::hypot(dx, dy);
  };
  std::size_t listed = particles.size();
  SplitMix64 rng{field.seed};
  std::int64_t placed = 0, attempts = 0, max_attempts = 10000 + 1000 * wanted;
  while (placed < wanted && attempts++ < max_attempts) {
    Particle p{{-sx / 2 + inset + wx * rng.uniform(), -sy / 2 + inset + wy * rng.uniform()},
               field.diameter_nm};
    bool ok = true;
    for (std::size_t k = 0; k < particles.size() && ok; ++k) {
      double need =
          k < listed ? (p.diameter_nm + particles[k].diameter_nm) / 2 : field.min_separation_nm;
      ok = separation(p, particles[k]) >= need;
    }
    if (!ok) continue;
    p.listed_center_nm = p.center_nm;
    particles.push_back(p);
    ++placed;
  }
  if (placed < wanted)
    table.fail("density_per_um2",
               fmt::format("could place only {} of {} particles at min_separation_nm = {} "
                           "(after {} attempts)",
                           placed, wanted, field.min_separation_nm, max_attempts));
}

}  // namespace delam::scenario
