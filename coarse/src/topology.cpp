#include "delam/coarse/topology.hpp"

#include <cstdint>
#include <unordered_map>

namespace delam::coarse {

Topology build_sheet_topology(const scenario::SheetLattice& lat) {
  const int nx = lat.nx, ny = lat.ny;
  Topology topo;
  topo.particles = lat.count();

  auto site = [&](int i, int j) { return lat.site(i, j); };
  auto upper_left = [&](int i, int j) { return lat.upper_left(i, j); };
  auto upper_right = [&](int i, int j) { return lat.upper_right(i, j); };

  std::unordered_map<std::uint64_t, int> bond_of;
  auto key = [](int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  };
  bond_of.reserve(static_cast<std::size_t>(3 * topo.particles));
  auto add_bond = [&](int a, int b) {
    if (a < 0 || b < 0) return;
    if (bond_of.emplace(key(a, b), static_cast<int>(topo.bonds.size())).second)
      topo.bonds.push_back({a, b});
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int here = site(i, j);
      add_bond(here, site(i + 1, j));
      add_bond(here, upper_left(i, j));
      add_bond(here, upper_right(i, j));
    }

  // Opposite vertices of each bond, collected from the triangles on either side.
  std::vector<std::array<int, 2>> wings(topo.bonds.size(), {-1, -1});
  auto add_wing = [&](int a, int b, int opposite) {
    auto& wing = wings[static_cast<std::size_t>(bond_of.at(key(a, b)))];
    wing[wing[0] < 0 ? 0 : 1] = opposite;
  };
  for (const auto& t : scenario::lattice_triangles(lat, true)) {
    add_wing(t[0], t[1], t[2]);
    add_wing(t[1], t[2], t[0]);
    add_wing(t[2], t[0], t[1]);
  }

  for (std::size_t b = 0; b < topo.bonds.size(); ++b)
    if (wings[b][1] >= 0)
      topo.quads.push_back({wings[b][0], topo.bonds[b].i, topo.bonds[b].j, wings[b][1]});
  return topo;
}

}  // namespace delam::coarse
