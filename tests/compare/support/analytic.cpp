#include "analytic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "delam/compare/surface.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::test {

std::string scenario_text(const std::string& name, double lx, double ly, bool periodic,
                          const std::string& extra, double lattice) {
  return fmt::format(
      "schema = 1\nname = \"{}\"\n[sheet]\nsize_nm = [{}, {}]\nboundary = "
      "\"{}\"\n{}\n[coarse]\nedge_band_nm = 1.0\n"
      "lattice = {}\n",
      name, lx, ly, periodic ? "periodic" : "open", extra, lattice);
}

std::string particle_table(double x, double y, double d) {
  return fmt::format("[[particles]]\ncenter_nm = [{}, {}]\ndiameter_nm = {}\n", x, y, d);
}

std::string nucleus_table(double x0, double y0, double x1, double y1, double w) {
  return fmt::format("[[nuclei]]\nfrom_nm = [{}, {}]\nto_nm = [{}, {}]\nwidth_nm = {}\n", x0, y0,
                     x1, y1, w);
}

compare::SheetState coarse_sheet(const scenario::Scenario& s, const HeightFn& f, double z0) {
  const auto lat = scenario::coarse_lattice(s);
  compare::SheetState st;
  st.label = "analytic";
  st.source = "<analytic>";
  st.model = "coarse";
  st.kind = compare::SheetKind::coarse;
  st.periodic = lat.periodic;
  if (st.periodic) {
    st.box_lx = lat.size_x();
    st.box_ly = lat.size_y();
    st.box_lo_x = -st.box_lx / 2;
    st.box_lo_y = -st.box_ly / 2;
  }
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) {
      Vec3 p = lat.position(i, j, 0);
      p.z = z0 + f(p.x, p.y);
      st.ids.push_back(lat.index(i, j) + 1);
      st.x.push_back(p);
      st.lines.push_back(0);
    }
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) st.reference.push_back(lat.position(i, j, 0));
  st.reference_source = "lattice";
  st.atom_volume_A3 = compare::coarse_atom_volume(s);
  return st;
}

compare::SheetState graphene_sheet(const scenario::Scenario& s, const HeightFn& f, double z0) {
  const double a = 1.42, cx = 3 * a, cy = std::sqrt(3.0) * a;
  const double Lx = s.sheet.size_nm.x * 10, Ly = s.sheet.size_nm.y * 10;
  const bool periodic = s.sheet.boundary == scenario::Boundary::periodic;
  const int nx = static_cast<int>(std::lround(Lx / cx)),
            ny = static_cast<int>(std::lround(Ly / cy));
  compare::SheetState st;
  st.label = "analytic-graphene";
  st.source = "<analytic>";
  st.model = "atomistic-A";
  st.kind = compare::SheetKind::atomistic;
  st.periodic = periodic;
  const double W = nx * cx, H = ny * cy;
  if (periodic) {
    st.box_lx = W;
    st.box_ly = H;
    st.box_lo_x = -W / 2;
    st.box_lo_y = -H / 2;
  }
  const double basis[4][2] = {{0, 0}, {a, 0}, {1.5 * a, 0.5 * cy}, {2.5 * a, 0.5 * cy}};
  std::int64_t id = 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (const auto& b : basis) {
        Vec3 p{-W / 2 + i * cx + b[0] + 0.25 * a, -H / 2 + j * cy + b[1] + 0.25 * cy, 0};
        p.z = z0 + f(p.x, p.y);
        st.ids.push_back(id++);
        st.x.push_back(p);
        st.lines.push_back(0);
      }
  st.atom_volume_A3 = compare::kGrapheneAreaPerAtom_A2 * compare::kGrapheneThickness_A;
  return st;
}

io::LammpsData sheet_data(const compare::SheetState& st, const scenario::Scenario& s) {
  io::LammpsData d;
  d.title = fmt::format("delam analytic sheet for scenario {}", s.name);
  d.style = io::AtomStyle::atomic;
  d.atom_types = 1;
  d.masses = {12.011};
  double zmin = 1e300, zmax = -1e300;
  for (const Vec3& p : st.x) {
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
  }
  if (st.periodic) {
    d.box.lo = {st.box_lo_x, st.box_lo_y, zmin - 10};
    d.box.hi = {st.box_lo_x + st.box_lx, st.box_lo_y + st.box_ly, zmax + 10};
  } else {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const Vec3& p : st.x) {
      xmin = std::min(xmin, p.x);
      xmax = std::max(xmax, p.x);
      ymin = std::min(ymin, p.y);
      ymax = std::max(ymax, p.y);
    }
    d.box.lo = {xmin - 10, ymin - 10, zmin - 10};
    d.box.hi = {xmax + 10, ymax + 10, zmax + 10};
  }
  for (std::size_t k = 0; k < st.x.size(); ++k) {
    io::DataAtom a;
    a.id = st.ids[k];
    a.type = 1;
    a.x = st.x[k];
    if (st.periodic) {
      const double ix = std::floor((a.x.x - d.box.lo.x) / st.box_lx),
                   iy = std::floor((a.x.y - d.box.lo.y) / st.box_ly);
      a.x.x -= ix * st.box_lx;
      a.x.y -= iy * st.box_ly;
      a.image = {static_cast<int>(ix), static_cast<int>(iy), 0};
    }
    d.atoms.push_back(a);
  }
  return d;
}

double segment_distance(double x, double y, double ax, double ay, double bx, double by) {
  const double vx = bx - ax, vy = by - ay, L2 = vx * vx + vy * vy;
  double t = L2 > 0 ? ((x - ax) * vx + (y - ay) * vy) / L2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(x - ax - t * vx, y - ay - t * vy);
}

HeightFn gaussian_ridge(double ax, double ay, double bx, double by, double H, double sigma) {
  return [=](double x, double y) {
    const double d = segment_distance(x, y, ax, ay, bx, by);
    return H * std::exp(-d * d / (2 * sigma * sigma));
  };
}

HeightFn nucleus_pair_field(bool joined) {
  return [joined](double x, double y) {
    const double n1 = gaussian_ridge(-300, -40, -100, -40, 15, 9)(x, y),
                 n2 = gaussian_ridge(300, 40, 100, 40, 15, 9)(x, y);
    const double w1 = joined ? gaussian_ridge(-100, -40, 0, 0, 10, 9)(x, y)
                             : gaussian_ridge(-100, -40, 60, -25, 10, 9)(x, y);
    const double w2 = joined ? gaussian_ridge(100, 40, 0, 0, 10, 9)(x, y)
                             : gaussian_ridge(100, 40, -60, 25, 10, 9)(x, y);
    return std::max({n1, n2, w1, w2});
  };
}

double tent(double x, double y, double cx, double cy, double R, double w) {
  const double r = std::hypot(x - cx, y - cy);
  return r < R ? R + std::sqrt(R * R - r * r) : 2 * R * std::exp(-(r - R) * (r - R) / (2 * w * w));
}

Measured measure(const compare::SheetState& sheet, const scenario::Scenario& s,
                 const compare::WrinkleOptions& o, double spacing) {
  Measured m;
  const compare::Triangulation tri = compare::sheet_triangulation(sheet, s);
  const compare::Grid g = compare::scenario_grid(s, sheet, spacing);
  m.conformed = compare::measure_z_conformed(sheet, s);
  m.field = compare::build_height_field(sheet, tri, g, m.conformed.z_A);
  m.wrinkles = compare::measure_wrinkles(m.field, s, o);
  return m;
}

}  // namespace delam::test
