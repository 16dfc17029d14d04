#include "delam/scenario/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace delam::scenario {

double SheetLattice::row_spacing() const { return a * std::sqrt(3.0) / 2.0; }

// The point set spans [-(nx-1)a/2 - a/4, (nx-1)a/2 + a/4] in x (odd rows are shifted by a/2),
// so x is offset by -a/4 to centre it; y rows are centred directly.
Vec3 SheetLattice::position(int i, int j, double z) const {
  double x = (i - (nx - 1) / 2.0) * a + ((j % 2) ? a / 2 : 0.0) - a / 4;
  double y = (j - (ny - 1) / 2.0) * row_spacing();
  return {x, y, z};
}

double SheetLattice::xmin() const { return -(nx - 1) / 2.0 * a - a / 4; }
double SheetLattice::xmax() const { return (nx - 1) / 2.0 * a + a / 4; }
double SheetLattice::ymin() const { return -(ny - 1) / 2.0 * row_spacing(); }
double SheetLattice::ymax() const { return (ny - 1) / 2.0 * row_spacing(); }

int SheetLattice::site(int i, int j) const {
  if (periodic) {
    i = (i % nx + nx) % nx;
    j = (j % ny + ny) % ny;
  } else if (i < 0 || i >= nx || j < 0 || j >= ny) {
    return -1;
  }
  return index(i, j);
}

std::vector<std::array<int, 3>> lattice_triangles(const SheetLattice& lat, bool across_seams) {
  std::vector<std::array<int, 3>> tris;
  tris.reserve(static_cast<std::size_t>(2) * lat.nx * lat.ny);
  const bool wrap_all = lat.periodic && across_seams;
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) {
      const int here = lat.index(i, j), right = lat.site(i + 1, j);
      const int ur = lat.upper_right(i, j), ul = lat.upper_left(i, j);
      auto add = [&](int a, int b, int c, bool crosses) {
        if (a < 0 || b < 0 || c < 0 || (crosses && !wrap_all)) return;
        tris.push_back({a, b, c});
      };
      // A triangle crosses a seam when one of its corners' column or row wrapped.
      const bool up_crosses = lat.periodic && (i + 1 >= lat.nx || j + 1 >= lat.ny);
      const bool down_crosses =
          lat.periodic && (j + 1 >= lat.ny || (j % 2 ? i + 1 >= lat.nx : i == 0));
      add(here, right, ur, up_crosses);
      add(here, ur, ul, down_crosses);
    }
  return tris;
}

SheetLattice coarse_lattice(const Scenario& s) {
  SheetLattice lat;
  // The one place of the coarsened spacing a' = c a (coarse::derive_constants takes it from here).
  lat.a = s.coarse.coarsening * s.coarse.lattice;
  lat.periodic = s.sheet.boundary == Boundary::periodic;
  double lx = s.sheet.size_A().x, ly = s.sheet.size_A().y;
  lat.nx = static_cast<int>(std::lround(lx / lat.a));
  double rows = ly / lat.row_spacing();
  lat.ny = lat.periodic ? 2 * static_cast<int>(std::lround(rows / 2))
                        : static_cast<int>(std::lround(rows));
  return lat;
}

std::string describe_lattice(const Scenario& s, const SheetLattice& lat) {
  std::string text = fmt::format("{:.2f} x {:.2f} nm ({} x {} = {} particles, {})",
                                 lat.size_x() / 10, lat.size_y() / 10, lat.nx, lat.ny, lat.count(),
                                 lat.periodic ? "periodic" : "open");
  if (std::abs(lat.size_x() / 10 - s.sheet.size_nm.x) > 1e-9 ||
      std::abs(lat.size_y() / 10 - s.sheet.size_nm.y) > 1e-9)
    text += fmt::format("; requested {} x {} nm", s.sheet.size_nm.x, s.sheet.size_nm.y);
  return text;
}

std::vector<std::string> coarse_resolution_notes(const Scenario& s, const SheetLattice& lattice) {
  std::vector<std::string> notes;
  const double min_nm = kResolvedDiameterSpacings * lattice.a / 10;
  std::size_t narrow = 0;
  double smallest = 1e300;
  for (const Particle& p : s.particles) {
    smallest = std::min(smallest, p.diameter_nm);
    if (p.diameter_nm < min_nm) ++narrow;
  }
  if (narrow)
    notes.push_back(fmt::format(
        "{} of {} particles (the smallest {} nm across) are narrower than {} lattice spacings "
        "({} nm): the coarse model does not resolve them and its sheet may sag past them",
        narrow, s.particles.size(), smallest, kResolvedDiameterSpacings, min_nm));
  for (std::size_t k = 0; k < s.nuclei.size(); ++k)
    if (2 * s.nuclei[k].half_width_A() < lattice.a)
      notes.push_back(fmt::format(
          "nucleus {} is {} nm wide, less than one lattice spacing ({} nm): it may hold no or few "
          "particles",
          k + 1, s.nuclei[k].width_nm, lattice.a / 10));
  return notes;
}

Vec3 ScalarLattice::position(int i, int j, double z) const {
  return {(i - (nx - 1) / 2.0) * a, (j - (ny - 1) / 2.0) * a, z};
}

int ScalarLattice::site(int i, int j) const {
  if (periodic) {
    i = (i % nx + nx) % nx;
    j = (j % ny + ny) % ny;
  } else if (i < 0 || i >= nx || j < 0 || j >= ny) {
    return -1;
  }
  return index(i, j);
}

ScalarLattice scalar_lattice(const Scenario& s) {
  ScalarLattice lat;
  lat.a = s.scalar.lattice_nm * kAngstromPerNm;
  lat.periodic = s.sheet.boundary == Boundary::periodic;
  // Rounded in double and saturated at INT_MAX: a tiny lattice_nm (1e-9) gives a count the
  // caller refuses by its size, not one wrapped through int into a "singular" solve.
  auto sites = [](double v) {
    const double r = std::round(v);
    return !(r < static_cast<double>(std::numeric_limits<int>::max()))
               ? std::numeric_limits<int>::max()
               : std::max(1, static_cast<int>(r));
  };
  lat.nx = sites(s.sheet.size_nm.x / s.scalar.lattice_nm);
  lat.ny = sites(s.sheet.size_nm.y / s.scalar.lattice_nm);
  return lat;
}

std::vector<std::array<int, 3>> scalar_lattice_triangles(const ScalarLattice& lat,
                                                         bool across_seams) {
  std::vector<std::array<int, 3>> tris;
  tris.reserve(static_cast<std::size_t>(2) * lat.nx * lat.ny);
  const bool wrap = lat.periodic && across_seams;
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) {
      if (!wrap && (i + 1 >= lat.nx || j + 1 >= lat.ny)) continue;
      const int p00 = lat.index(i, j), p10 = lat.site(i + 1, j), p01 = lat.site(i, j + 1),
                p11 = lat.site(i + 1, j + 1);
      tris.push_back({p00, p10, p11});
      tris.push_back({p00, p11, p01});
    }
  return tris;
}

}  // namespace delam::scenario
