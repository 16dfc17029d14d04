#include "delam/compare/height.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "delam/common/error.hpp"

namespace delam::compare {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

double percentile(std::vector<double> v, double p) {
  const auto k =
      static_cast<std::size_t>(std::clamp(p / 100.0, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

ConformedLevel measure_z_conformed(const SheetState& sh, const scenario::Scenario& s,
                                   const ConformedOptions& o) {
  ConformedLevel c;
  if (sh.x.empty()) throw Error("z_conformed: the sheet has no atoms");
  c.contact_range_A = sh.kind == SheetKind::coarse ? s.coarse.wall_cutoff + 0.5
                                                   : s.atomistic.protocol.contact_distance;
  c.lowest_A = sh.x[0].z;
  std::size_t touching = 0;
  for (const Vec3& p : sh.x) {
    c.lowest_A = std::min(c.lowest_A, p.z);
    if (p.z <= c.contact_range_A) ++touching;
  }
  c.attached_fraction = static_cast<double>(touching) / static_cast<double>(sh.x.size());
  c.attached = touching > 0;
  std::vector<double> far;
  far.reserve(sh.x.size());
  for (const Vec3& p : sh.x) {
    bool near = false;
    for (const auto& part : s.particles) {
      const double R = part.radius_A();
      const double margin = o.particle_margin_A >= 0 ? o.particle_margin_A : std::max(2 * R, 20.0);
      double dx = p.x - part.center_A().x, dy = p.y - part.center_A().y;
      if (sh.periodic) {
        dx -= sh.box_lx * std::round(dx / sh.box_lx);
        dy -= sh.box_ly * std::round(dy / sh.box_ly);
      }
      if (dx * dx + dy * dy < (R + margin) * (R + margin)) {
        near = true;
        break;
      }
    }
    if (!near) far.push_back(p.z);
  }
  if (far.size() < 3) {
    far.clear();
    for (const Vec3& p : sh.x) far.push_back(p.z);
    c.method = "all atoms (none far from the particles)";
  }
  const double low = percentile(far, o.percentile);
  std::vector<double> level;
  for (double z : far)
    if (z <= low + o.band_A && z >= low - o.band_A) level.push_back(z);
  c.z_A = median(level);
  c.atoms_used = level.size();
  c.contact_fraction = static_cast<double>(level.size()) / static_cast<double>(far.size());
  if (c.method.empty())
    c.method = fmt::format(
        "median z of the {} atoms within {} A of the {}th percentile of the {} atoms away from "
        "the particles",
        level.size(), o.band_A, o.percentile, far.size());
  c.measured_z_A = c.z_A;
  if (o.fixed_A) {
    c.z_A = *o.fixed_A;
    c.method =
        fmt::format("given (--z-conformed); the atoms' own level is {:.3f} A", c.measured_z_A);
  } else if (!c.attached) {
    c.z_A = 0;
    c.method = fmt::format(
        "the substrate plane z = 0: no sheet atom within {:.2f} A of the substrate (lowest at "
        "{:.2f} A), so there is no conformed level",
        c.contact_range_A, c.lowest_A);
  }
  return c;
}

namespace {

/// Outermost coordinate per 1 nm bin along an edge, median over the bins of the middle 80 %.
/// axis 0: edges at x (bins along y), 1: edges at y; side -1 = min, +1 = max.
double edge_position(const std::vector<Vec3>& x, int axis, int side, double lo, double hi) {
  const double span = hi - lo, a = lo + 0.1 * span, b = hi - 0.1 * span;
  const int nb = std::max(1, static_cast<int>(std::floor((b - a) / 10.0)));
  std::vector<double> best(static_cast<std::size_t>(nb), kNaN);
  for (const Vec3& p : x) {
    const double along = axis == 0 ? p.y : p.x, coord = axis == 0 ? p.x : p.y;
    if (along < a || along >= b) continue;
    const auto k =
        static_cast<std::size_t>(std::min(nb - 1, static_cast<int>((along - a) / (b - a) * nb)));
    if (std::isnan(best[k]) || (side < 0 ? coord < best[k] : coord > best[k])) best[k] = coord;
  }
  std::vector<double> v;
  for (double d : best)
    if (!std::isnan(d)) v.push_back(d);
  return median(v);
}

void extents(const std::vector<Vec3>& x, double& xmin, double& xmax, double& ymin, double& ymax) {
  xmin = ymin = 1e300;
  xmax = ymax = -1e300;
  for (const Vec3& p : x) {
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
}

std::array<double, 4> edges_of(const std::vector<Vec3>& x, double xmin, double xmax, double ymin,
                               double ymax) {
  return {edge_position(x, 0, -1, ymin, ymax), edge_position(x, 0, +1, ymin, ymax),
          edge_position(x, 1, -1, xmin, xmax), edge_position(x, 1, +1, xmin, xmax)};
}

}  // namespace

EdgeReport measure_edges(const SheetState& sh, const scenario::Scenario& s) {
  EdgeReport e;
  if (sh.periodic) return e;
  e.applicable = true;
  double xmin, xmax, ymin, ymax;
  double cx = 0, cy = 0;
  if (!sh.reference.empty()) {
    extents(sh.reference, xmin, xmax, ymin, ymax);
    e.nominal_A = edges_of(sh.reference, xmin, xmax, ymin, ymax);
    for (const Vec3& p : sh.reference) {
      cx += p.x;
      cy += p.y;
    }
    cx /= static_cast<double>(sh.reference.size());
    cy /= static_cast<double>(sh.reference.size());
    e.reference = sh.reference_source;
  } else {
    xmax = s.sheet.half_size_A().x;
    ymax = s.sheet.half_size_A().y;
    xmin = -xmax;
    ymin = -ymax;
    e.nominal_A = {xmin, xmax, ymin, ymax};
    e.reference = "the scenario's nominal sheet edges (+-size/2; no start state in the run)";
  }
  e.measured_A = edges_of(sh.x, xmin, xmax, ymin, ymax);
  const double sign[4] = {1, -1, 1, -1};
  for (std::size_t k = 0; k < 4; ++k)
    e.contraction_nm[k] = sign[k] * (e.measured_A[k] - e.nominal_A[k]) / 10.0;
  double mx = 0, my = 0;
  for (const Vec3& p : sh.x) {
    mx += p.x;
    my += p.y;
  }
  mx /= static_cast<double>(sh.x.size());
  my /= static_cast<double>(sh.x.size());
  e.centroid_drift_x_nm = (mx - cx) / 10.0;
  e.centroid_drift_y_nm = (my - cy) / 10.0;
  return e;
}

bool HeightField::at(double x, double y, double& h_out, double* trace, double* szz) const {
  double v[3] = {kNaN, kNaN, kNaN};
  if (!sampler || !sampler->sample(x, y, v)) return false;
  h_out = v[0] - z_conformed_A;
  if (trace) *trace = has_stress ? v[1] : kNaN;
  if (szz) *szz = has_stress ? v[2] : kNaN;
  return true;
}

std::size_t HeightField::valid_cells() const {
  return static_cast<std::size_t>(
      std::count_if(h.begin(), h.end(), [](double v) { return !std::isnan(v); }));
}

HeightField build_height_field(const SheetState& sh, const Triangulation& tri, const Grid& g,
                               double zc) {
  HeightField f;
  f.grid = g;
  f.z_conformed_A = zc;
  f.has_stress = !sh.stress.empty();
  std::vector<std::vector<double>> fields(1);
  fields[0].reserve(sh.x.size());
  for (const Vec3& p : sh.x) fields[0].push_back(p.z);
  if (f.has_stress) {
    if (!(sh.atom_volume_A3 > 0))
      throw Error("per-atom volume must be positive to convert stress/atom");
    const double to_GPa = 1e-4 / sh.atom_volume_A3;
    fields.emplace_back();
    fields.emplace_back();
    for (const auto& st : sh.stress) {
      fields[1].push_back((st[0] + st[1] + st[2]) * to_GPa);
      fields[2].push_back(st[2] * to_GPa);
    }
  }
  f.sampler = std::make_shared<SurfaceSampler>(sh, tri, std::move(fields));
  f.h.assign(g.size(), kNaN);
  f.trace_GPa.assign(g.size(), kNaN);
  f.szz_GPa.assign(g.size(), kNaN);
  double v[3];
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (!f.sampler->sample(g.x(i), g.y(j), v)) continue;
      const std::size_t k = g.index(i, j);
      f.h[k] = v[0] - zc;
      if (f.has_stress) {
        f.trace_GPa[k] = v[1];
        f.szz_GPa[k] = v[2];
      }
    }
  return f;
}

}  // namespace delam::compare
