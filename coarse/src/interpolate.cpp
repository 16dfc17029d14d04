#include "delam/coarse/interpolate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace delam::coarse {

namespace {

/// Closest point of triangle (a, b, c) to p in x-y, as barycentric weights (all >= 0), and the
/// distance to it (0 inside), A.
struct Nearest {
  std::array<double, 3> w{};
  double distance = std::numeric_limits<double>::infinity();
};

Nearest nearest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  Nearest n;
  const double l1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / det;
  const double l2 = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
  const double l0 = 1 - l1 - l2;
  if (l0 >= 0 && l1 >= 0 && l2 >= 0) {
    n.w = {l0, l1, l2};
    n.distance = 0;
    return n;
  }
  // Outside: the nearest of the three edges' closest points.
  const Vec3* v[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Vec3& s = *v[e];
    const Vec3& t = *v[(e + 1) % 3];
    const double ex = t.x - s.x, ey = t.y - s.y;
    const double f =
        std::clamp(((p.x - s.x) * ex + (p.y - s.y) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    const double dx = s.x + f * ex - p.x, dy = s.y + f * ey - p.y;
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d < n.distance) {
      n.distance = d;
      n.w = {0, 0, 0};
      n.w[static_cast<std::size_t>(e)] = 1 - f;
      n.w[static_cast<std::size_t>((e + 1) % 3)] = f;
    }
  }
  return n;
}

/// Floor of v, wrapped into [0, n) when periodic.
int wrapped_floor(double v, int n, bool periodic) {
  const int i = static_cast<int>(std::floor(v));
  return periodic ? ((i % n) + n) % n : i;
}

}  // namespace

std::string sheets_compatible(const scenario::SheetLattice& s, const scenario::SheetLattice& t) {
  if (s.periodic != t.periodic)
    return fmt::format("one sheet is periodic and the other open ({} -> {})",
                       s.periodic ? "periodic" : "open", t.periodic ? "periodic" : "open");
  if (s.periodic &&
      (std::abs(s.size_x() - t.size_x()) > 1e-6 || std::abs(s.size_y() - t.size_y()) > 1e-6))
    return fmt::format("periodic boxes differ ({:.4f} x {:.4f} A -> {:.4f} x {:.4f} A)", s.size_x(),
                       s.size_y(), t.size_x(), t.size_y());
  if (s.nx < 2 || s.ny < 2) return "the source lattice has fewer than two rows or columns";
  return {};
}

InterpolatedState interpolate_sheet(const scenario::SheetLattice& src, std::span<const Vec3> xs,
                                    const scenario::SheetLattice& tgt, double margin) {
  InterpolatedState out;
  out.x.resize(static_cast<std::size_t>(tgt.count()));
  const double h = src.row_spacing();
  const Vec3 origin = src.position(0, 0, 0);  // row 0 starts here; odd rows a/2 to the right
  const int last_strip = src.periodic ? src.ny - 1 : src.ny - 2;
  for (int tj = 0; tj < tgt.ny; ++tj)
    for (int ti = 0; ti < tgt.nx; ++ti) {
      const Vec3 p0 = tgt.position(ti, tj, 0);
      Vec3 p = p0;
      if (src.periodic) {  // into the source's cell, then its strip
        p.x -= src.size_x() * std::floor((p.x - origin.x) / src.size_x());
        p.y -= src.size_y() * std::floor((p.y - origin.y) / src.size_y());
      }
      const int j =
          std::clamp(wrapped_floor((p.y - origin.y) / h, src.ny, src.periodic), 0, last_strip);
      const double row_x = src.position(0, j, 0).x;
      const int ig = std::clamp(static_cast<int>(std::floor((p.x - row_x) / src.a)), -1,
                                src.nx - (src.periodic ? 1 : 2) + 1);
      Nearest best;
      std::array<int, 3> corners{};
      for (int i = ig - 1; i <= ig + 1; ++i) {
        // The up and down triangles of site (i, j), with unwrapped references (lattice_triangles).
        const int odd = j % 2;
        const std::array<std::array<int, 2>, 3> up = {{{i, j}, {i + 1, j}, {i + odd, j + 1}}};
        const std::array<std::array<int, 2>, 3> down = {
            {{i, j}, {i + odd, j + 1}, {i + odd - 1, j + 1}}};
        for (const auto& tri : {up, down}) {
          std::array<int, 3> idx{};
          std::array<Vec3, 3> ref{};
          bool valid = true;
          for (int k = 0; k < 3; ++k) {
            idx[static_cast<std::size_t>(k)] = src.site(tri[k][0], tri[k][1]);
            ref[static_cast<std::size_t>(k)] = src.position(tri[k][0], tri[k][1], 0);
            valid = valid && idx[static_cast<std::size_t>(k)] >= 0;
          }
          if (!valid) continue;
          const Nearest n = nearest_on_triangle(p, ref[0], ref[1], ref[2]);
          if (n.distance < best.distance) best = n, corners = idx;
        }
      }
      const int site = tgt.index(ti, tj);
      if (!(best.distance <= margin)) {
        out.gap = CoverageGap{site, p0, best.distance};
        out.x.clear();
        return out;
      }
      Vec3 x{p0.x, p0.y, 0};
      for (int k = 0; k < 3; ++k) {
        const auto c = static_cast<std::size_t>(corners[static_cast<std::size_t>(k)]);
        const int ci = static_cast<int>(c) % src.nx, cj = static_cast<int>(c) / src.nx;
        const Vec3 r = src.position(ci, cj, 0);
        const double w = best.w[static_cast<std::size_t>(k)];
        x.x += w * (xs[c].x - r.x);
        x.y += w * (xs[c].y - r.y);
        x.z += w * xs[c].z;
      }
      out.x[static_cast<std::size_t>(site)] = x;
    }
  return out;
}

}  // namespace delam::coarse
