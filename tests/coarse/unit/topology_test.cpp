// Sheet topology: counts against Euler's formula, quadruplet structure, periodic wrapping.
#include "delam/coarse/topology.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "delam/coarse/terms/improper_harmonic.hpp"

namespace delam::coarse {
namespace {

scenario::SheetLattice lattice(int nx, int ny, bool periodic) {
  scenario::SheetLattice lat;
  lat.nx = nx;
  lat.ny = ny;
  lat.periodic = periodic;
  return lat;
}

std::set<std::pair<int, int>> bond_set(const Topology& t) {
  std::set<std::pair<int, int>> s;
  for (const Bond& b : t.bonds) s.insert({std::min(b.i, b.j), std::max(b.i, b.j)});
  return s;
}

TEST(Topology, OpenSheetCountsMatchEuler) {
  for (auto [nx, ny] : {std::pair{5, 4}, {8, 7}, {13, 10}}) {
    const Topology t = build_sheet_topology(lattice(nx, ny, false));
    const int v = nx * ny;
    const int e = (nx - 1) * ny + (ny - 1) * (2 * nx - 1);
    const int faces = (ny - 1) * (2 * nx - 2);
    EXPECT_EQ(static_cast<int>(t.bonds.size()), e);
    EXPECT_EQ(v - e + faces, 1);  // planar, simply connected
    // Each interior edge is shared by two triangles: 3F = 2 E_int + E_boundary.
    const int interior = 3 * faces - e;
    EXPECT_EQ(static_cast<int>(t.quads.size()), interior);
    EXPECT_EQ(bond_set(t).size(), t.bonds.size());  // no duplicates
  }
}

TEST(Topology, PeriodicSheetIsSixCoordinated) {
  const Topology t = build_sheet_topology(lattice(6, 8, true));
  EXPECT_EQ(t.bonds.size(), 3u * 48);
  EXPECT_EQ(t.quads.size(), 3u * 48);
  std::vector<int> degree(48, 0);
  for (const Bond& b : t.bonds) {
    ++degree[b.i];
    ++degree[b.j];
  }
  for (int d : degree) EXPECT_EQ(d, 6);
  EXPECT_EQ(bond_set(t).size(), t.bonds.size());
}

TEST(Topology, QuadsAreTwoTrianglesOnABond) {
  for (bool periodic : {false, true}) {
    const Topology t = build_sheet_topology(lattice(7, 6, periodic));
    const auto bonds = bond_set(t);
    auto bonded = [&](int a, int b) { return bonds.count({std::min(a, b), std::max(a, b)}) == 1; };
    for (const Quad& q : t.quads) {
      EXPECT_TRUE(bonded(q.j, q.k));
      EXPECT_TRUE(bonded(q.i, q.j) && bonded(q.i, q.k));
      EXPECT_TRUE(bonded(q.l, q.j) && bonded(q.l, q.k));
      EXPECT_NE(q.i, q.l);
    }
  }
}

TEST(Topology, FlatSheetHasChiPiForEveryQuad) {
  const auto lat = lattice(9, 8, false);
  const Topology t = build_sheet_topology(lat);
  std::vector<Vec3> x(static_cast<std::size_t>(lat.count()));
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) x[lat.index(i, j)] = lat.position(i, j, 3.0);
  for (auto kernel : {scenario::BendingKernel::lammps, scenario::BendingKernel::exact}) {
    ImproperHarmonic p{1.0, std::numbers::pi, kernel};
    for (const Quad& q : t.quads)
      EXPECT_NEAR(improper_angle(p, x[q.i], x[q.j], x[q.k], x[q.l]), std::numbers::pi, 1e-7);
  }
}

}  // namespace
}  // namespace delam::coarse
