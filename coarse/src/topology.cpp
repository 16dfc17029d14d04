#include "delam/coarse/topology.hpp"

#include <cstdint>
#include <unordered_map>

namespace delam::coarse {

Topology build_sheet_topology(const scenario::SheetLattice& lat) {
  const int nx = lat.nx, ny = lat.ny;
  Topology topo;
  topo.particles = lat.count();

  // Lattice site (i, j) -> index, wrapping across seams when periodic; -1 if off an open sheet.
  auto site = [&](int i, int j) -> int {
    if (lat.periodic) {
      i = (i % nx + nx) % nx;
      j = (j % ny + ny) % ny;
    } else if (i < 0 || i >= nx || j < 0 || j >= ny) {
      return -1;
    }
    return lat.index(i, j);
  };
  // Upper neighbours of (i, j): odd rows are shifted right by a/2.
  auto upper_left = [&](int i, int j) { return site(j % 2 ? i : i - 1, j + 1); };
  auto upper_right = [&](int i, int j) { return site(j % 2 ? i + 1 : i, j + 1); };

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
  auto add_triangle = [&](int a, int b, int c) {
    if (a < 0 || b < 0 || c < 0) return;
    add_wing(a, b, c);
    add_wing(b, c, a);
    add_wing(c, a, b);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      int here = site(i, j);
      add_triangle(here, site(i + 1, j), upper_right(i, j));  // pointing up
      add_triangle(here, upper_right(i, j), upper_left(i, j));  // pointing down
    }

  for (std::size_t b = 0; b < topo.bonds.size(); ++b)
    if (wings[b][1] >= 0)
      topo.quads.push_back({wings[b][0], topo.bonds[b].i, topo.bonds[b].j, wings[b][1]});
  return topo;
}

}  // namespace delam::coarse
