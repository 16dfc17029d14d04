#include "delam/compare/grid.hpp"

#include <fmt/format.h>

#include "delam/common/error.hpp"

namespace delam::compare {

Grid scenario_grid(const scenario::Scenario& s, const SheetState& sheet, double spacing) {
  if (!(spacing > 0)) throw Error(fmt::format("grid spacing = {}: must be positive", spacing));
  Grid g;
  if (sheet.periodic) {
    g.periodic = true;
    g.nx = std::max(4, static_cast<int>(std::lround(sheet.box_lx / spacing)));
    g.ny = std::max(4, static_cast<int>(std::lround(sheet.box_ly / spacing)));
    g.dx = sheet.box_lx / g.nx;
    g.dy = sheet.box_ly / g.ny;
    g.x0 = sheet.box_lo_x;
    g.y0 = sheet.box_lo_y;
  } else {
    const double hx = s.sheet.half_size_A().x, hy = s.sheet.half_size_A().y;
    const int kx = static_cast<int>(std::floor(hx / spacing + 1e-9)),
              ky = static_cast<int>(std::floor(hy / spacing + 1e-9));
    g.dx = g.dy = spacing;
    g.nx = 2 * kx + 1;
    g.ny = 2 * ky + 1;
    g.x0 = -kx * spacing;
    g.y0 = -ky * spacing;
  }
  if (g.size() > 200'000'000u)
    throw Error(fmt::format("grid of {} x {} nodes is too large: use a coarser --grid-spacing",
                            g.nx, g.ny));
  return g;
}

std::optional<double> bilinear(const Grid& g, const Field& f, double x, double y) {
  const double fx = (x - g.x0) / g.dx, fy = (y - g.y0) / g.dy;
  int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
  const double tx = fx - i, ty = fy - j;
  int i1 = i + 1, j1 = j + 1;
  if (!g.periodic) {
    // Points exactly on the last row/column use the cell below.
    if (i == g.nx - 1 && tx < 1e-9) {
      i1 = i;
    }
    if (j == g.ny - 1 && ty < 1e-9) {
      j1 = j;
    }
  }
  if (!g.wrap(i, j) || !g.wrap(i1, j1)) return std::nullopt;
  const double a = f[g.index(i, j)], b = f[g.index(i1, j)], c = f[g.index(i, j1)],
               d = f[g.index(i1, j1)];
  if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) return std::nullopt;
  return (1 - ty) * ((1 - tx) * a + tx * b) + ty * ((1 - tx) * c + tx * d);
}

}  // namespace delam::compare
