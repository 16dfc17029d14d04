#pragma once
// The coarse-grained triangular lattice a scenario's [sheet] defines.
#include <array>
#include <string>
#include <vector>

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

  /// Index of site (i, j), wrapped across the seams when periodic; -1 when off an open sheet.
  int site(int i, int j) const;
  /// The neighbours of (i, j) in the row above (odd rows are shifted right by a/2).
  int upper_left(int i, int j) const { return site(j % 2 ? i : i - 1, j + 1); }
  int upper_right(int i, int j) const { return site(j % 2 ? i + 1 : i, j + 1); }
};

/// Every triangle of the lattice as site indices (counter-clockwise in x-y): per site (i, j) the
/// one pointing up, {(i, j), (i+1, j), upper right}, and the one pointing down, {(i, j), upper
/// right, upper left}. Periodic lattices include the triangles across the seams only when
/// `across_seams` is set.
std::vector<std::array<int, 3>> lattice_triangles(const SheetLattice& lattice, bool across_seams);

/// NX = round(Lx / a), NY = round(Ly / (a sqrt(3)/2)) (rounded up to even for periodic), with
/// a = coarse.coarsening x coarse.lattice (A): the coarsened spacing, defined here only.
SheetLattice coarse_lattice(const Scenario& s);

/// "40.00 x 39.84 nm (80 x 92 particles)", with a note when it differs from the request.
std::string describe_lattice(const Scenario& s, const SheetLattice& lattice);

/// Notes on features the coarse lattice (spacing a) cannot resolve: particles whose diameter is
/// below kResolvedDiameterSpacings * a (a sphere of radius below one spacing fits between lattice
/// points, so the coarse sheet can sag past it) and nuclei narrower than one spacing. Empty when
/// all resolve.
inline constexpr double kResolvedDiameterSpacings = 2.0;
std::vector<std::string> coarse_resolution_notes(const Scenario& s, const SheetLattice& lattice);

/// The square lattice of the scalar height-field model (README "Scalar height-field model"):
/// nx x ny sites of spacing a, the point set centred on the origin; site (i, j) has index
/// j * nx + i (dump id index + 1). Periodic lattices tile the box nx a by ny a.
struct ScalarLattice {
  double a = 5.0;      ///< spacing, A
  int nx = 0, ny = 0;  ///< sites per row, rows
  bool periodic = false;

  double size_x() const { return nx * a; }  ///< A (the periodic box)
  double size_y() const { return ny * a; }  ///< A
  int count() const { return nx * ny; }
  int index(int i, int j) const { return j * nx + i; }
  /// ((i - (nx-1)/2) a, (j - (ny-1)/2) a, z), A.
  Vec3 position(int i, int j, double z) const;
  /// Index of site (i, j), wrapped across the seams when periodic; -1 when off an open sheet.
  int site(int i, int j) const;
};

/// NX = round(Lx / a), NY = round(Ly / a) with a = scalar.lattice_nm (at least 1 each).
ScalarLattice scalar_lattice(const Scenario& s);

/// The square lattice as triangles (two per cell, counter-clockwise), across the periodic seams
/// when `across_seams` is set.
std::vector<std::array<int, 3>> scalar_lattice_triangles(const ScalarLattice& lattice,
                                                         bool across_seams);

}  // namespace delam::scenario
