#include "particle_field.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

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

double particle_field_packing_limit(double wx, double wy, double s, bool periodic) {
  const double hex = 2.0 / (std::numbers::sqrt3 * s * s);  // centres per nm^2, densest packing
  if (periodic) return wx * wy * hex;
  // Groemer (1960): at most 2A/(sqrt3 s^2) + P/(2s) + 1 points s apart in a convex region of area
  // A and perimeter P (here the rectangle the centres may occupy).
  return wx * wy * hex + (wx + wy) / s + 1.0;
}

void place_particle_field(TomlTable& table, const ParticleField& field, const SheetLattice& lat,
                          std::vector<Particle>& particles) {
  const double sx = lat.size_x() / 10, sy = lat.size_y() / 10;  // nm
  const double requested = field.density_per_um2 * sx * sy * 1e-6;
  const double r = field.diameter_nm / 2, s = field.min_separation_nm;
  const double inset = lat.periodic ? 0.0 : r + field.margin_nm;
  const double wx = sx - 2 * inset, wy = sy - 2 * inset;
  if (requested >= 0.5 && (wx <= 0 || wy <= 0))
    table.fail("diameter_nm", "particles (with margin_nm) do not fit on the sheet");
  // Refuse up front what cannot fit: random sequential addition reaches at most ~55 % of the
  // densest packing, so a request beyond the packing limit could only spin through its attempts.
  const double limit = requested >= 0.5 ? particle_field_packing_limit(wx, wy, s, lat.periodic) : 0;
  if (requested >= 0.5 && requested > limit)
    table.fail("density_per_um2",
               fmt::format("asks for {:.4g} particles on the {:.2f} x {:.2f} nm sheet, but at most "
                           "{:.4g} centres min_separation_nm = {} apart fit in its {:.2f} x {:.2f} "
                           "nm placement area (densest packing)",
                           requested, sx, sy, std::floor(limit), s, wx, wy));
  const auto wanted = static_cast<std::int64_t>(std::llround(requested));
  if (wanted == 0) return;

  auto wrap = [&](double d, double period) {
    return lat.periodic ? d - period * std::round(d / period) : d;
  };
  if (wanted > kMaxSubstrateParticles)
    table.fail("density_per_um2",
               fmt::format("asks for {} particles, more than the limit of {} substrate particles",
                           wanted, kMaxSubstrateParticles));
  // Field particles live in a grid of cells at least s wide (linked lists: head per cell, next
  // per particle), so a candidate is checked against the 3 x 3 neighbouring cells only and
  // placement is linear in the attempts, not quadratic. At most ~4 cells per wanted particle.
  const double per_axis = 2 * std::ceil(std::sqrt(static_cast<double>(wanted))) + 1;
  const int cx = std::max(1, static_cast<int>(std::min(per_axis, std::floor(sx / s))));
  const int cy = std::max(1, static_cast<int>(std::min(per_axis, std::floor(sy / s))));
  std::vector<std::int64_t> head(static_cast<std::size_t>(cx) * static_cast<std::size_t>(cy), -1);
  std::vector<std::int64_t> next;
  next.reserve(static_cast<std::size_t>(wanted));
  auto cell_of = [&](double v, double size, int n) {
    const int c = static_cast<int>(std::floor((v + size / 2) / size * n));
    return std::clamp(c, 0, n - 1);
  };
  auto cell_index = [&](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(cx) + static_cast<std::size_t>(i);
  };
  const std::size_t listed = particles.size();
  auto fits = [&](const Particle& p) {
    for (std::size_t k = 0; k < listed; ++k) {
      const double dx = wrap(p.center_nm.x - particles[k].center_nm.x, sx),
                   dy = wrap(p.center_nm.y - particles[k].center_nm.y, sy);
      if (std::hypot(dx, dy) < (p.diameter_nm + particles[k].diameter_nm) / 2) return false;
    }
    const int i0 = cell_of(p.center_nm.x, sx, cx), j0 = cell_of(p.center_nm.y, sy, cy);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        int i = i0 + di, j = j0 + dj;
        if (lat.periodic) {
          i = (i % cx + cx) % cx;
          j = (j % cy + cy) % cy;
        } else if (i < 0 || i >= cx || j < 0 || j >= cy) {
          continue;
        }
        for (std::int64_t k = head[cell_index(i, j)]; k >= 0;
             k = next[static_cast<std::size_t>(k)]) {
          const Particle& q = particles[listed + static_cast<std::size_t>(k)];
          const double dx = wrap(p.center_nm.x - q.center_nm.x, sx),
                       dy = wrap(p.center_nm.y - q.center_nm.y, sy);
          if (std::hypot(dx, dy) < s) return false;
        }
      }
    return true;
  };
  SplitMix64 rng{field.seed};
  // Bounded by the request (itself bounded by the packing limit above): a field that jams
  // before it is complete is reported after at most 10000 + 1000 attempts per particle.
  const std::int64_t max_attempts = 10000 + 1000 * wanted;
  std::int64_t placed = 0, attempts = 0;
  while (placed < wanted && attempts++ < max_attempts) {
    Particle p{{-sx / 2 + inset + wx * rng.uniform(), -sy / 2 + inset + wy * rng.uniform()},
               field.diameter_nm};
    if (!fits(p)) continue;
    const std::size_t c =
        cell_index(cell_of(p.center_nm.x, sx, cx), cell_of(p.center_nm.y, sy, cy));
    next.push_back(head[c]);
    head[c] = placed;
    p.listed_center_nm = p.center_nm;
    particles.push_back(p);
    ++placed;
  }
  if (placed < wanted)
    table.fail("density_per_um2",
               fmt::format("could place only {} of {} particles at min_separation_nm = {} "
                           "(after {} attempts; random placement jams near 55 % of the densest "
                           "packing, {:.4g} here)",
                           placed, wanted, s, max_attempts, std::floor(limit)));
}

}  // namespace delam::scenario
