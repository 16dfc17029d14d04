#include "delam/atomistic/setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"

namespace delam::atomistic {
namespace {

using scenario::AtomisticModel;

constexpr std::array<std::array<double, 3>, 8> kDiamondBasis{{{0.0, 0.0, 0.0},
                                                              {0.0, 0.5, 0.5},
                                                              {0.5, 0.0, 0.5},
                                                              {0.5, 0.5, 0.0},
                                                              {0.25, 0.25, 0.25},
                                                              {0.25, 0.75, 0.75},
                                                              {0.75, 0.25, 0.75},
                                                              {0.75, 0.75, 0.25}}};

[[noreturn]] void fail(const scenario::Scenario& s, std::string_view key, std::string_view value,
                       std::string_view reason) {
  throw InputError(s.source.string(), 0, key, value, reason);
}

/// Cells n within +-5 % of `wanted` (at least +-1 cell) whose length n * cell fits the Si lattice
/// with the least strain; returns {n, silicon cells}.
std::pair<int, int> commensurate(double wanted, double cell, double a) {
  const int n0 = std::max(1, static_cast<int>(std::lround(wanted / cell)));
  const int span = std::max(1, static_cast<int>(std::floor(0.05 * n0)));
  int best = n0, best_m = 1;
  double best_strain = 1e300;
  for (int n = std::max(1, n0 - span); n <= n0 + span; ++n) {
    const double length = n * cell;
    const int m = std::max(1, static_cast<int>(std::lround(length / a)));
    const double strain = std::abs(length / m / a - 1.0);
    if (strain < best_strain - 1e-12 ||
        (std::abs(strain - best_strain) <= 1e-12 && std::abs(n - n0) < std::abs(best - n0))) {
      best = n;
      best_m = m;
      best_strain = strain;
    }
  }
  return {best, best_m};
}

}  // namespace

double GrapheneLattice::cell_y() const { return std::sqrt(3.0) * d; }

std::size_t AtomisticSetup::primary_spheres() const {
  return static_cast<std::size_t>(
      std::count_if(spheres.begin(), spheres.end(), [](const Sphere& sp) { return !sp.image; }));
}

GrapheneLattice graphene_lattice(const scenario::Scenario& s) {
  GrapheneLattice lat;
  lat.d = s.atomistic.bond_length;
  lat.periodic = s.sheet.boundary == scenario::Boundary::periodic;
  const double lx = s.sheet.size_A().x, ly = s.sheet.size_A().y;
  // Counted in floating point before any integer is formed (4 atoms per 3d x sqrt3 d cell; the
  // model-B slab: 8 atoms per a^3 under the sheet and its margin).
  double atoms = 4 * (lx / lat.cell_x()) * (ly / lat.cell_y());
  if (s.atomistic.model == AtomisticModel::silicon) {
    const auto& si = s.atomistic.silicon;
    const double margin = lat.periodic ? 0.0 : 2 * si.margin_nm * scenario::kAngstromPerNm;
    atoms += 8 * (lx + margin) * (ly + margin) * (si.thickness_nm * scenario::kAngstromPerNm) /
             (si.lattice * si.lattice * si.lattice);
  }
  const double cells_along = std::max(lx / lat.cell_x(), ly / lat.cell_y());
  if (!(cells_along <= static_cast<double>(kMaxAtomisticAtoms)))
    fail(s, "sheet.size_nm", fmt::format("[{}, {}]", s.sheet.size_nm.x, s.sheet.size_nm.y),
         fmt::format("the atomistic sheet would have {:.3g} cells along one side, more than the "
                     "limit of {} atoms",
                     cells_along, kMaxAtomisticAtoms));
  if (!(atoms <= static_cast<double>(kMaxAtomisticAtoms)))
    fail(s, "sheet.size_nm", fmt::format("[{}, {}]", s.sheet.size_nm.x, s.sheet.size_nm.y),
         fmt::format("the atomistic model {} would have {:.3g} atoms (~{} at ~{} bytes each), more "
                     "than the limit of {} atoms",
                     scenario::to_string(s.atomistic.model), atoms,
                     format_bytes(atoms * kAtomisticBytesPerAtom), kAtomisticBytesPerAtom,
                     kMaxAtomisticAtoms));
  if (lat.periodic && s.atomistic.model == AtomisticModel::silicon) {
    const auto& si = s.atomistic.silicon;
    const auto [nx, mx] = commensurate(lx, lat.cell_x(), si.lattice);
    const auto [ny, my] = commensurate(ly, lat.cell_y(), si.lattice);
    lat.nx = nx;
    lat.ny = ny;
    const double sx = lat.size_x() / mx / si.lattice - 1, sy = lat.size_y() / my / si.lattice - 1;
    if (std::max(std::abs(sx), std::abs(sy)) > si.max_strain)
      fail(
          s, "atomistic.silicon.max_strain", fmt::format("{}", si.max_strain),
          fmt::format("no periodic graphene box within 5 % of the requested {} x {} nm fits the Si "
                      "lattice (best strain {:.4f} x {:.4f})",
                      s.sheet.size_nm.x, s.sheet.size_nm.y, sx, sy));
  } else {
    lat.nx = std::max(1, static_cast<int>(std::lround(lx / lat.cell_x())));
    lat.ny = std::max(1, static_cast<int>(std::lround(ly / lat.cell_y())));
  }
  return lat;
}

std::string describe_lattice(const scenario::Scenario& s, const GrapheneLattice& lat) {
  std::string text = fmt::format("{:.2f} x {:.2f} nm ({} x {} cells = {} C, {})", lat.size_x() / 10,
                                 lat.size_y() / 10, lat.nx, lat.ny, lat.atoms(),
                                 lat.periodic ? "periodic" : "open");
  if (std::abs(lat.size_x() / 10 - s.sheet.size_nm.x) > 1e-9 ||
      std::abs(lat.size_y() / 10 - s.sheet.size_nm.y) > 1e-9)
    text += fmt::format("; requested {} x {} nm", s.sheet.size_nm.x, s.sheet.size_nm.y);
  return text;
}

namespace {

/// In-plane extent of the sheet atoms, A (periodic: the box).
struct SheetExtent {
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
};

/// The graphene sheet atoms, ids 1..sheet_atoms (set.x, z = 0): the lattice's 4-atom cells
/// (zigzag along y, x = armchair), centred on the origin; open sheets drop their one-bond atoms.
/// Returns the sheet's extent.
SheetExtent place_graphene(const GrapheneLattice& lat, AtomisticSetup& set) {
  const double d = lat.d, ax = lat.cell_x(), ay = lat.cell_y();
  const double lx = lat.size_x(), ly = lat.size_y();
  const std::array<std::array<double, 2>, 4> basis{
      {{0, 0}, {d, 0}, {1.5 * d, ay / 2}, {2.5 * d, ay / 2}}};
  double x0, y0;
  if (lat.periodic) {
    x0 = -lx / 2 + d / 4;  // no atom on a box face
    y0 = -ly / 2 + ay / 4;
  } else {
    // bounding box of the atoms (x from basis 1 of the first column to basis 2 of the last) centred
    x0 = -(d + (lat.nx - 1) * ax + 1.5 * d) / 2;
    y0 = -((lat.ny - 1) * ay + ay / 2) / 2;
  }
  set.sheet_atoms = lat.atoms();
  set.x.reserve(static_cast<std::size_t>(set.sheet_atoms));
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i)
      for (std::size_t k = 0; k < basis.size(); ++k) {
        if (!lat.periodic &&
            ((i == 0 && k == 0) || (i == lat.nx - 1 && k == 3) || (i == 0 && j == 0 && k == 1) ||
             (i == lat.nx - 1 && j == lat.ny - 1 && k == 2)))
          continue;  // one-bond atoms
        set.x.push_back({x0 + i * ax + basis[k][0], y0 + j * ay + basis[k][1], 0.0});
      }
  if (static_cast<std::int64_t>(set.x.size()) != set.sheet_atoms)
    throw Error("graphene lattice: atom count mismatch");
  SheetExtent e;
  e.xlo = lat.periodic ? -lx / 2 : x0 + d;
  e.xhi = lat.periodic ? lx / 2 : -(x0 + d);
  e.ylo = lat.periodic ? -ly / 2 : y0;
  e.yhi = lat.periodic ? ly / 2 : -y0;
  return e;
}

/// The scenario's particles as spheres on z = 0 (centre at z = R, A), in the scenario's layout
/// (already rotated by particle_rotation_deg: one layout for every model); periodic sheets wrap
/// the centres into the box and refuse a particle wider than it, open sheets refuse a particle
/// that is off the sheet.
void place_particles(const scenario::Scenario& s, const SheetExtent& e, AtomisticSetup& set) {
  const auto& at = s.atomistic;
  const GrapheneLattice& lat = set.lattice;
  const double lx = lat.size_x(), ly = lat.size_y();
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const auto& p = s.particles[k];
    const double r = p.radius_A();
    double cx = p.center_A().x;
    double cy = p.center_A().y;
    const std::string key = fmt::format("particles[{}].center_nm", k);
    const std::string value = fmt::format("[{}, {}]", p.listed_center_nm.x, p.listed_center_nm.y);
    if (lat.periodic) {
      if (2 * r >= std::min(lx, ly))
        fail(s, fmt::format("particles[{}].diameter_nm", k), fmt::format("{}", p.diameter_nm),
             "the particle does not fit in the periodic box");
      cx -= lx * std::floor(cx / lx + 0.5);
      cy -= ly * std::floor(cy / ly + 0.5);
    } else if (cx - r < e.xlo || cx + r > e.xhi || cy - r < e.ylo || cy + r > e.yhi) {
      fail(
          s, key, value,
          fmt::format("rotated by atomistic.particle_rotation_deg = {} to ({:.3f}, {:.3f}) nm, the "
                      "particle (diameter {} nm) is off the {:.2f} x {:.2f} nm atomistic sheet",
                      at.particle_rotation_deg, cx / 10, cy / 10, p.diameter_nm,
                      (e.xhi - e.xlo) / 10, (e.yhi - e.ylo) / 10));
    }
    set.spheres.push_back({{cx, cy, r}, r, static_cast<int>(k), false});
  }
}

/// Periodic sheets: the images (of the 8 neighbouring cells) of every primary sphere that reach
/// within its interaction reach, max(R + interaction_range, clearance R) + 1 A, of the box.
void add_periodic_images(AtomisticSetup& set, double clearance) {
  const double lx = set.lattice.size_x(), ly = set.lattice.size_y();
  const std::size_t primaries = set.spheres.size();
  for (std::size_t k = 0; k < primaries; ++k) {
    const Sphere sp = set.spheres[k];
    const double reach = std::max(sp.radius + set.interaction_range, clearance * sp.radius) + 1.0;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        if (i == 0 && j == 0) continue;
        const double cx = sp.center.x + i * lx, cy = sp.center.y + j * ly;
        const double dx = std::max(0.0, std::abs(cx) - lx / 2),
                     dy = std::max(0.0, std::abs(cy) - ly / 2);
        if (std::hypot(dx, dy) < reach)
          set.spheres.push_back({{cx, cy, sp.center.z}, sp.radius, sp.particle, true, i, j});
      }
  }
}

/// Cells [first, second] of a lattice with origin o and spacing `cell` that cover [lo, hi] with
/// one cell to spare on each side.
std::pair<int, int> lattice_range(double lo, double hi, double o, double cell) {
  return {static_cast<int>(std::floor((lo - o) / cell)) - 1,
          static_cast<int>(std::ceil((hi - o) / cell)) + 1};
}

/// Model B: the frozen diamond Si slab (-thickness < z <= 0, the top atomic layer at z = 0;
/// periodic: strained to the box, open: the sheet plus margin) and each particle carved from
/// the same crystal (its atoms inside the sphere, z > 0); appended to set.x with their types
/// (sheet atoms C). Returns the slab's lowest atom z, A.
double build_silicon(const scenario::Scenario& s, const SheetExtent& e, AtomisticSetup& set) {
  const auto& at = s.atomistic;
  const GrapheneLattice& lat = set.lattice;
  const double lx = lat.size_x(), ly = lat.size_y();
  SiliconSlab& si = set.silicon;
  si.a = at.silicon.lattice;
  const double a = si.a;
  double ox, oy;  // lattice origin in-plane
  if (lat.periodic) {
    si.cells_x = std::max(1, static_cast<int>(std::lround(lx / a)));
    si.cells_y = std::max(1, static_cast<int>(std::lround(ly / a)));
    si.ax = lx / si.cells_x;
    si.ay = ly / si.cells_y;
    si.xlo = -lx / 2;
    si.xhi = lx / 2;
    si.ylo = -ly / 2;
    si.yhi = ly / 2;
    ox = -lx / 2 + si.ax / 8;  // no atom on a box face
    oy = -ly / 2 + si.ay / 8;
  } else {
    const double margin = at.silicon.margin_nm * scenario::kAngstromPerNm;
    si.ax = si.ay = a;
    si.xlo = e.xlo - margin;
    si.xhi = e.xhi + margin;
    si.ylo = e.ylo - margin;
    si.yhi = e.yhi + margin;
    ox = oy = 0;
  }
  si.strain_x = si.ax / a - 1;
  si.strain_y = si.ay / a - 1;
  const double thickness = at.silicon.thickness_nm * scenario::kAngstromPerNm;
  const double eps = 1e-9;
  // slab: -thickness < z <= 0, the top atomic layer exactly at z = 0
  const int kz_lo = -static_cast<int>(std::ceil(thickness / a)) - 1;
  std::pair<int, int> rx, ry;
  if (lat.periodic) {
    rx = {0, si.cells_x - 1};
    ry = {0, si.cells_y - 1};
  } else {
    rx = lattice_range(si.xlo, si.xhi, ox, si.ax);
    ry = lattice_range(si.ylo, si.yhi, oy, si.ay);
  }
  const std::size_t before = set.x.size();
  set.x.reserve(before +
                static_cast<std::size_t>(8.0 * (rx.second - rx.first + 1) *
                                         (ry.second - ry.first + 1) * (thickness / a + 1)));
  for (int kz = kz_lo; kz <= 0; ++kz)
    for (int j = ry.first; j <= ry.second; ++j)
      for (int i = rx.first; i <= rx.second; ++i)
        for (const auto& b : kDiamondBasis) {
          const Vec3 p{ox + (i + b[0]) * si.ax, oy + (j + b[1]) * si.ay, (kz + b[2]) * a};
          if (p.z > eps || p.z <= -thickness) continue;
          if (!lat.periodic && (p.x < si.xlo || p.x >= si.xhi || p.y < si.ylo || p.y >= si.yhi))
            continue;
          set.x.push_back(p);
        }
  set.slab_atoms = static_cast<std::int64_t>(set.x.size() - before);
  // particles: the crystal's own atoms inside each sphere (z > 0); periodic ones wrapped
  for (const Sphere& sp : set.spheres) {
    if (sp.image) continue;
    const auto qx = lattice_range(sp.center.x - sp.radius, sp.center.x + sp.radius, ox, si.ax);
    const auto qy = lattice_range(sp.center.y - sp.radius, sp.center.y + sp.radius, oy, si.ay);
    const int qz = static_cast<int>(std::ceil(2 * sp.radius / a)) + 1;
    for (int kz = 0; kz <= qz; ++kz)
      for (int j = qy.first; j <= qy.second; ++j)
        for (int i = qx.first; i <= qx.second; ++i)
          for (const auto& b : kDiamondBasis) {
            Vec3 p{ox + (i + b[0]) * si.ax, oy + (j + b[1]) * si.ay, (kz + b[2]) * a};
            if (p.z <= eps) continue;
            const Vec3 r = p - sp.center;
            if (dot(r, r) > sp.radius * sp.radius) continue;
            if (lat.periodic) {
              p.x -= lx * std::floor((p.x + lx / 2) / lx);
              p.y -= ly * std::floor((p.y + ly / 2) / ly);
            }
            set.x.push_back(p);
            ++set.particle_atoms;
          }
  }
  set.type.assign(set.x.size(), kSiliconType);
  std::fill(set.type.begin(), set.type.begin() + set.sheet_atoms, kCarbonType);
  si.bottom = 0;
  set.substrate_top = 0;
  for (std::size_t n = static_cast<std::size_t>(set.sheet_atoms); n < set.x.size(); ++n) {
    si.bottom = std::min(si.bottom, set.x[n].z);
    set.substrate_top = std::max(set.substrate_top, set.x[n].z);
  }
  return si.bottom;
}

/// Stage (ii): every sheet atom at z = start_height (substrate top + interaction range +
/// start_gap, A), and the contact criterion's population: sheet atoms farther (in-plane) than
/// clearance x R from every sphere; refuses a setup with none.
void place_sheet_and_count_away(const scenario::Scenario& s, AtomisticSetup& set,
                                double clearance) {
  set.start_height = set.substrate_top + set.interaction_range + s.atomistic.protocol.start_gap;
  for (std::int64_t n = 0; n < set.sheet_atoms; ++n)
    set.x[static_cast<std::size_t>(n)].z = set.start_height;
  for (std::int64_t n = 0; n < set.sheet_atoms; ++n) {
    const Vec3& p = set.x[static_cast<std::size_t>(n)];
    bool away = true;
    for (const Sphere& sp : set.spheres)
      away = away && std::hypot(p.x - sp.center.x, p.y - sp.center.y) > clearance * sp.radius;
    set.away_atoms += away;
  }
  if (set.away_atoms == 0)
    fail(s, "atomistic.protocol.particle_clearance", fmt::format("{}", clearance),
         "no sheet atom is that many particle radii from every particle: the contact criterion "
         "would measure nothing (use a larger sheet or a smaller clearance)");
}

/// The data-file box, A: periodic, the sheet's cell; open, the sheet (and model B's slab) plus
/// 1 A; in z from below the substrate (substrate_bottom) to above the sheet.
void set_box(const SheetExtent& e, double substrate_bottom, AtomisticSetup& set) {
  const GrapheneLattice& lat = set.lattice;
  const double lx = lat.size_x(), ly = lat.size_y();
  if (lat.periodic) {
    set.box_lo = {-lx / 2, -ly / 2, 0};
    set.box_hi = {lx / 2, ly / 2, 0};
  } else {
    set.box_lo = {e.xlo - 1, e.ylo - 1, 0};
    set.box_hi = {e.xhi + 1, e.yhi + 1, 0};
    if (set.model == AtomisticModel::silicon) {
      set.box_lo.x = std::min(set.box_lo.x, set.silicon.xlo - 1);
      set.box_lo.y = std::min(set.box_lo.y, set.silicon.ylo - 1);
      set.box_hi.x = std::max(set.box_hi.x, set.silicon.xhi + 1);
      set.box_hi.y = std::max(set.box_hi.y, set.silicon.yhi + 1);
    }
  }
  set.box_lo.z = std::min(0.0, substrate_bottom) - 1;
  set.box_hi.z = set.start_height + 1;
}

}  // namespace

AtomisticSetup build_setup(const scenario::Scenario& s) {
  const auto& at = s.atomistic;
  if (s.sheet.layers != 1)
    fail(s, "sheet.layers", std::to_string(s.sheet.layers),
         "the atomistic setups are monolayer graphene (paper, Appendix C)");
  AtomisticSetup set;
  set.model = at.model;
  set.lattice = graphene_lattice(s);
  const GrapheneLattice& lat = set.lattice;
  set.periodic = lat.periodic;
  if (lat.nx < 2 || lat.ny < 2 || (lat.periodic && (lat.size_x() < 20.0 || lat.size_y() < 20.0)))
    fail(s, "sheet.size_nm", fmt::format("[{}, {}]", s.sheet.size_nm.x, s.sheet.size_nm.y),
         "too small for an atomistic sheet (at least 2 x 2 nm)");

  const SheetExtent sheet = place_graphene(lat, set);
  const double clearance = at.protocol.particle_clearance;
  place_particles(s, sheet, set);
  set.interaction_range = at.model == AtomisticModel::lj_wall ? at.lj.cutoff : kCSiTersoffRange;
  if (lat.periodic) add_periodic_images(set, clearance);

  double substrate_bottom = 0;
  if (at.model == AtomisticModel::silicon) {
    substrate_bottom = build_silicon(s, sheet, set);
  } else {
    set.type.assign(set.x.size(), kCarbonType);
    for (const Sphere& sp : set.spheres)
      set.substrate_top = std::max(set.substrate_top, 2 * sp.radius);
  }
  place_sheet_and_count_away(s, set, clearance);
  set_box(sheet, substrate_bottom, set);
  return set;
}

}  // namespace delam::atomistic
