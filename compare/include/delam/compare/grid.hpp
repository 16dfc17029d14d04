#pragma once
// The regular grid every height field of a scenario lives on, and fields on it.
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "delam/compare/sheet.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::compare {

/// Nodes (x0 + i dx, y0 + j dy), i < nx, j < ny, A. Periodic grids wrap with periods nx dx and
/// ny dy (the periodic cell). Fields are row-major: index j * nx + i.
struct Grid {
  double x0 = 0, y0 = 0, dx = 5, dy = 5;
  int nx = 0, ny = 0;
  bool periodic = false;

  double x(int i) const { return x0 + i * dx; }
  double y(int j) const { return y0 + j * dy; }
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  }
  double period_x() const { return nx * dx; }
  double period_y() const { return ny * dy; }
  double cell_area() const { return dx * dy; }
  /// Wrap node indices on periodic grids; false when (i, j) is off an open grid.
  bool wrap(int& i, int& j) const {
    if (periodic) {
      i = ((i % nx) + nx) % nx;
      j = ((j % ny) + ny) % ny;
      return true;
    }
    return i >= 0 && j >= 0 && i < nx && j < ny;
  }
  /// In-plane separation b - a (minimum image when periodic), A.
  void delta(double ax, double ay, double bx, double by, double& ddx, double& ddy) const {
    ddx = bx - ax;
    ddy = by - ay;
    if (periodic) {
      ddx -= period_x() * std::round(ddx / period_x());
      ddy -= period_y() * std::round(ddy / period_y());
    }
  }
};

/// The scenario's grid. Open sheets: nodes centred on the origin (a node at x = y = 0) covering
/// the requested sheet size, spacing `spacing` A. Periodic sheets: the periodic cell
/// [lo, lo + L) of `sheet` with nx = round(Lx / spacing) nodes (dx = Lx / nx), likewise y.
Grid scenario_grid(const scenario::Scenario& s, const SheetState& sheet, double spacing);

/// A scalar field on a grid; NaN marks cells outside the sheet ("masked, never zero").
using Field = std::vector<double>;

/// Bilinear interpolation of `f` at (x, y) A; nullopt outside the grid or next to a masked node.
std::optional<double> bilinear(const Grid& g, const Field& f, double x, double y);

}  // namespace delam::compare
