#pragma once
// The coarse-grained triangular lattice a scenario's [sheet] defines.
#include <string>

#include "delam/common/vec3.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::scenario {

/// Triangular lattice: nx particles per row, ny rows, spacing a, odd rows shifted by a/2,
/// the point set centred on the origin (its bounding box centre at x = y = 0).
/// Particle (i, j) has index j * nx + i (LAMMPS id index + 1).
struct SheetLattice {
  double a = 5.0;      ///< spacing, A
  int nx = 0, ny = 0;  ///< particles per row, rows
  bool periodic = false;

  double row_spacing() const;  ///< a sqrt(3)/2, A
  /// Sheet size nx a by ny a sqrt(3)/2 (= the periodic box), A.
  double size_x() const { return nx * a; }
  double size_y() const { return ny * row_spacing(); }
  int count() const { return nx * ny; }
  int index(int i, int j) const { return j * nx + i; }
  Vec3 position(int i, int j, double z) const;
  /// Bounding box of the points (open sheets), A.
  double xmin() const, xmax() const, ymin() const, ymax() const;
};

/// NX = round(Lx / a), NY = round(Ly / (a sqrt(3)/2)) (rounded up to even for periodic).
SheetLattice coarse_lattice(const Scenario& s);

/// "40.00 x 39.84 nm (80 x 92 particles)", with a note when it differs from the request.
std::string describe_lattice(const Scenario& s, const SheetLattice& lattice);

}  // namespace delam::scenario
