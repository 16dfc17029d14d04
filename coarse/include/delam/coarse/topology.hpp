#pragma once
// Topology of a coarse-grained sheet: index lists, kept apart from the state arrays.
#include <array>
#include <vector>

#include "delam/scenario/lattice.hpp"

namespace delam::coarse {

/// Particles i, j (0-based indices into the state arrays) joined by a stretching spring.
struct Bond {
  int i, j;
};

/// Bending quadruplet (I, J, K, L) as LAMMPS improper_style harmonic orders it: J-K is the edge
/// shared by triangles (I, J, K) and (J, K, L); I and L are the opposite "wing" particles.
struct Quad {
  int i, j, k, l;
};

struct Topology {
  int particles = 0;
  std::vector<Bond> bonds;
  std::vector<Quad> quads;
};

/// Every nearest-neighbour pair of the triangular lattice is a bond, every pair of triangles
/// sharing an edge is a quadruplet (J, K = the bond, in bond order); periodic lattices wrap both
/// across the seams. Order is deterministic: bonds by (j, i) lattice scan, quads by bond.
Topology build_sheet_topology(const scenario::SheetLattice& lattice);

}  // namespace delam::coarse
