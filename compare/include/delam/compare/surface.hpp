#pragma once
// The sheet's own triangulation and linear interpolation on it.
#include <array>
#include <string>
#include <vector>

#include "delam/compare/grid.hpp"
#include "delam/compare/sheet.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::compare {

struct Triangulation {
  std::vector<std::array<int, 3>> triangles;  ///< indices into SheetState::x
  std::string method;                         ///< for reports
};

/// The coarse lattice's triangles (the triangles of the model's bonds), wrapping across seams on
/// periodic lattices; particle index = lattice index (id - 1).
Triangulation lattice_triangulation(const scenario::SheetLattice& lattice);

/// Delaunay triangulation (OpenCV Subdiv2D) of the in-plane positions, for atomistic sheets:
/// triangles with a projected edge longer than max_edge_A are dropped (open edges and holes are
/// not bridged); max_edge_A = 0 picks 2 x the median edge length. Periodic sheets are
/// triangulated with ghost images across the seams, each triangle kept once.
Triangulation delaunay_triangulation(const SheetState& sheet, double max_edge_A = 0);

/// The scalar model's square lattice, two triangles per cell, wrapping across periodic seams;
/// site index = lattice index (id - 1).
Triangulation scalar_lattice_triangulation(const scenario::ScalarLattice& lattice);

/// The lattice triangulation for coarse and scalar sheets, Delaunay otherwise.
Triangulation sheet_triangulation(const SheetState& sheet, const scenario::Scenario& s);

/// Linear interpolation of per-atom fields on the triangulation.
class SurfaceSampler {
 public:
  /// fields[f][atom]: per-atom values; fields[0] is used to pick the top surface at folds.
  /// Usually fields[0] = z (A).
  SurfaceSampler(const SheetState& sheet, const Triangulation& tri,
                 std::vector<std::vector<double>> fields);

  /// Every field at (x, y) (A), interpolated linearly in the triangle that contains the point;
  /// where several triangles cover it (a fold or overhang) the one with the largest fields[0].
  /// Returns false (out untouched) outside the sheet.
  bool sample(double x, double y, double* out) const;
  std::size_t fields() const { return fields_.size(); }

 private:
  struct Tri {
    double x[3], y[3];  // vertex coordinates, unwrapped to be contiguous
    double xmin, xmax, ymin, ymax;
    int v[3];
    double inv_det;
  };
  bool inside(const Tri& t, double px, double py, double l[3]) const;

  std::vector<Tri> tris_;
  std::vector<std::vector<double>> fields_;
  bool periodic_ = false;
  double lo_x_ = 0, lo_y_ = 0, lx_ = 0, ly_ = 0;
  double bx0_ = 0, by0_ = 0, binx_ = 1, biny_ = 1;
  int nbx_ = 0, nby_ = 0;
  std::vector<std::uint32_t> bin_start_, bin_items_;
};

}  // namespace delam::compare
