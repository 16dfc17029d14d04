#include "delam/compare/surface.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "delam/common/error.hpp"

namespace delam::compare {

Triangulation lattice_triangulation(const scenario::SheetLattice& lat) {
  Triangulation t;
  t.method = fmt::format("coarse lattice triangles ({} x {})", lat.nx, lat.ny);
  t.triangles = scenario::lattice_triangles(lat, true);
  return t;
}

Triangulation scalar_lattice_triangulation(const scenario::ScalarLattice& lat) {
  Triangulation t;
  t.method = fmt::format("scalar square lattice triangles ({} x {})", lat.nx, lat.ny);
  t.triangles = scenario::scalar_lattice_triangles(lat, true);
  return t;
}

Triangulation delaunay_triangulation(const SheetState& s, double max_edge) {
  const std::size_t n = s.x.size();
  if (n < 3) throw Error(fmt::format("{}: {} atoms cannot form a surface", s.source, n));
  // Points (and ghost images across periodic seams) with the atom each one stands for.
  std::vector<double> px, py;
  std::vector<int> atom;
  px.reserve(n);
  py.reserve(n);
  atom.reserve(n);
  double lo_x = 0, lo_y = 0;
  if (s.periodic) {
    lo_x = s.box_lo_x;
    lo_y = s.box_lo_y;
  }
  for (std::size_t k = 0; k < n; ++k) {
    double x = s.x[k].x, y = s.x[k].y;
    if (s.periodic) {
      x = lo_x + std::fmod(std::fmod(x - lo_x, s.box_lx) + s.box_lx, s.box_lx);
      y = lo_y + std::fmod(std::fmod(y - lo_y, s.box_ly) + s.box_ly, s.box_ly);
    }
    px.push_back(x);
    py.push_back(y);
    atom.push_back(static_cast<int>(k));
  }
  if (s.periodic) {
    const double margin = 12.0;  // A: many graphene bonds; enough for any triangle crossing a seam
    for (std::size_t k = 0; k < n; ++k) {
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy) {
          if (sx == 0 && sy == 0) continue;
          const double x = px[k] + sx * s.box_lx, y = py[k] + sy * s.box_ly;
          if (x < lo_x - margin || x > lo_x + s.box_lx + margin || y < lo_y - margin ||
              y > lo_y + s.box_ly + margin)
            continue;
          px.push_back(x);
          py.push_back(y);
          atom.push_back(static_cast<int>(k));
        }
    }
  }
  const double xmin = *std::min_element(px.begin(), px.end()),
               xmax = *std::max_element(px.begin(), px.end());
  const double ymin = *std::min_element(py.begin(), py.end()),
               ymax = *std::max_element(py.begin(), py.end());
  cv::Subdiv2D subdiv(cv::Rect(-2, -2, static_cast<int>(std::ceil(xmax - xmin)) + 5,
                               static_cast<int>(std::ceil(ymax - ymin)) + 5));
  // Subdiv2D works in float: insert coordinates relative to the bounding box corner.
  std::unordered_map<std::uint64_t, int> point_atom;
  point_atom.reserve(px.size());
  auto key = [](float a, float b) {
    std::uint32_t ua, ub;
    std::memcpy(&ua, &a, 4);
    std::memcpy(&ub, &b, 4);
    return (static_cast<std::uint64_t>(ua) << 32) | ub;
  };
  // Graphene hexagons are co-circular sextets: their Delaunay triangulation is not unique, and
  // ghost copies across a periodic seam could be split differently (gaps). A deterministic
  // per-atom jitter of <= 0.01 A (the same for an atom and its images) makes it unique; the
  // interpolation itself uses the true positions.
  auto jitter = [](int a, int axis) {
    std::uint64_t z = static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull +
                      static_cast<std::uint64_t>(axis + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return 0.02 * (static_cast<double>(z >> 11) / 9007199254740992.0 - 0.5);
  };
  for (std::size_t k = 0; k < px.size(); ++k) {
    const float fx = static_cast<float>(px[k] + jitter(atom[k], 0) - xmin),
                fy = static_cast<float>(py[k] + jitter(atom[k], 1) - ymin);
    if (point_atom.emplace(key(fx, fy), static_cast<int>(k)).second)
      subdiv.insert(cv::Point2f(fx, fy));
  }
  std::vector<cv::Vec6f> list;
  subdiv.getTriangleList(list);

  struct Cand {
    std::array<int, 3> p;
    double longest;
  };
  std::vector<Cand> cands;
  cands.reserve(list.size());
  std::vector<double> edges;
  edges.reserve(list.size());
  for (const cv::Vec6f& v : list) {
    Cand c{};
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      auto it = point_atom.find(key(v[2 * k], v[2 * k + 1]));
      if (it == point_atom.end()) {
        ok = false;
        break;
      }
      c.p[static_cast<std::size_t>(k)] = it->second;
    }
    if (!ok) continue;
    c.longest = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = c.p[static_cast<std::size_t>(k)],
                b = c.p[static_cast<std::size_t>((k + 1) % 3)];
      c.longest = std::max(
          c.longest, std::hypot(px[static_cast<std::size_t>(a)] - px[static_cast<std::size_t>(b)],
                                py[static_cast<std::size_t>(a)] - py[static_cast<std::size_t>(b)]));
    }
    edges.push_back(c.longest);
    cands.push_back(c);
  }
  if (cands.empty())
    throw Error(fmt::format("{}: the sheet's atoms could not be triangulated", s.source));
  if (!(max_edge > 0)) {
    std::nth_element(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(edges.size() / 2),
                     edges.end());
    max_edge = 2.0 * edges[edges.size() / 2];
  }
  Triangulation t;
  t.method = fmt::format("Delaunay of in-plane positions (OpenCV Subdiv2D), edges <= {:.2f} A{}",
                         max_edge, s.periodic ? ", periodic images" : "");
  for (const Cand& c : cands) {
    if (c.longest > max_edge) continue;
    if (s.periodic) {
      // Keep the copy whose centroid lies in the primary cell.
      double cx = 0, cy = 0;
      for (int p : c.p) {
        cx += px[static_cast<std::size_t>(p)] / 3;
        cy += py[static_cast<std::size_t>(p)] / 3;
      }
      if (cx < lo_x || cx >= lo_x + s.box_lx || cy < lo_y || cy >= lo_y + s.box_ly) continue;
    }
    t.triangles.push_back({atom[static_cast<std::size_t>(c.p[0])],
                           atom[static_cast<std::size_t>(c.p[1])],
                           atom[static_cast<std::size_t>(c.p[2])]});
  }
  return t;
}

Triangulation sheet_triangulation(const SheetState& sheet, const scenario::Scenario& s) {
  if (sheet.kind == SheetKind::coarse) return lattice_triangulation(scenario::coarse_lattice(s));
  if (sheet.kind == SheetKind::scalar)
    return scalar_lattice_triangulation(scenario::scalar_lattice(s));
  return delaunay_triangulation(sheet);
}

SurfaceSampler::SurfaceSampler(const SheetState& s, const Triangulation& tri,
                               std::vector<std::vector<double>> fields)
    : fields_(std::move(fields)) {
  for (const auto& f : fields_)
    if (f.size() != s.x.size()) throw Error("SurfaceSampler: every field needs one value per atom");
  periodic_ = s.periodic;
  lo_x_ = s.box_lo_x;
  lo_y_ = s.box_lo_y;
  lx_ = s.box_lx;
  ly_ = s.box_ly;
  tris_.reserve(tri.triangles.size());
  double edge_sum = 0;
  for (const auto& v : tri.triangles) {
    Tri t{};
    for (int k = 0; k < 3; ++k) {
      t.v[k] = v[static_cast<std::size_t>(k)];
      t.x[k] = s.x[static_cast<std::size_t>(t.v[k])].x;
      t.y[k] = s.x[static_cast<std::size_t>(t.v[k])].y;
    }
    if (periodic_) {
      // Wrap the first vertex into the cell, the others next to it.
      const double wx = lo_x_ + std::fmod(std::fmod(t.x[0] - lo_x_, lx_) + lx_, lx_);
      const double wy = lo_y_ + std::fmod(std::fmod(t.y[0] - lo_y_, ly_) + ly_, ly_);
      for (int k = 1; k < 3; ++k) {
        double dx = t.x[k] - t.x[0], dy = t.y[k] - t.y[0];
        dx -= lx_ * std::round(dx / lx_);
        dy -= ly_ * std::round(dy / ly_);
        t.x[k] = wx + dx;
        t.y[k] = wy + dy;
      }
      t.x[0] = wx;
      t.y[0] = wy;
    }
    const double det =
        (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
    if (std::abs(det) < 1e-10)
      continue;  // seen edge-on (a vertical wall): no area to interpolate on
    t.inv_det = 1.0 / det;
    t.xmin = std::min({t.x[0], t.x[1], t.x[2]});
    t.xmax = std::max({t.x[0], t.x[1], t.x[2]});
    t.ymin = std::min({t.y[0], t.y[1], t.y[2]});
    t.ymax = std::max({t.y[0], t.y[1], t.y[2]});
    edge_sum += (t.xmax - t.xmin) + (t.ymax - t.ymin);
    tris_.push_back(t);
  }
  if (tris_.empty()) throw Error(fmt::format("{}: no usable triangles in the sheet", s.source));
  // Uniform bins about two triangle sizes wide; on periodic sheets they tile the cell exactly.
  double bin = std::max(0.5, edge_sum / static_cast<double>(tris_.size()));
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Tri& t : tris_) {
    xmin = std::min(xmin, t.xmin);
    xmax = std::max(xmax, t.xmax);
    ymin = std::min(ymin, t.ymin);
    ymax = std::max(ymax, t.ymax);
  }
  const double area = (xmax - xmin) * (ymax - ymin);
  if (area / (bin * bin) > 5e7) bin = std::sqrt(area / 5e7);
  if (periodic_) {
    bx0_ = lo_x_;
    by0_ = lo_y_;
    nbx_ = std::max(1, static_cast<int>(std::floor(lx_ / bin)));
    nby_ = std::max(1, static_cast<int>(std::floor(ly_ / bin)));
    binx_ = lx_ / nbx_;
    biny_ = ly_ / nby_;
  } else {
    bx0_ = xmin;
    by0_ = ymin;
    binx_ = biny_ = bin;
    nbx_ = std::max(1, static_cast<int>(std::floor((xmax - xmin) / bin)) + 1);
    nby_ = std::max(1, static_cast<int>(std::floor((ymax - ymin) / bin)) + 1);
  }
  auto for_bins = [&](const Tri& t, auto&& f) {
    const int i0 = static_cast<int>(std::floor((t.xmin - bx0_) / binx_)),
              i1 = static_cast<int>(std::floor((t.xmax - bx0_) / binx_));
    const int j0 = static_cast<int>(std::floor((t.ymin - by0_) / biny_)),
              j1 = static_cast<int>(std::floor((t.ymax - by0_) / biny_));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        int ii = i, jj = j;
        if (periodic_) {
          ii = ((ii % nbx_) + nbx_) % nbx_;
          jj = ((jj % nby_) + nby_) % nby_;
        } else if (ii < 0 || jj < 0 || ii >= nbx_ || jj >= nby_) {
          continue;
        }
        f(static_cast<std::size_t>(jj) * static_cast<std::size_t>(nbx_) +
          static_cast<std::size_t>(ii));
      }
  };
  const std::size_t nbins = static_cast<std::size_t>(nbx_) * static_cast<std::size_t>(nby_);
  std::vector<std::uint32_t> count(nbins + 1, 0);
  for (const Tri& t : tris_) for_bins(t, [&](std::size_t b) { ++count[b + 1]; });
  for (std::size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
  bin_start_ = count;
  bin_items_.resize(count.back());
  std::vector<std::uint32_t> fill(count.begin(), count.end() - 1);
  for (std::uint32_t k = 0; k < tris_.size(); ++k)
    for_bins(tris_[k], [&](std::size_t b) { bin_items_[fill[b]++] = k; });
}

bool SurfaceSampler::inside(const Tri& t, double px, double py, double l[3]) const {
  const double eps = 1e-9;
  l[1] = ((px - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (py - t.y[0])) * t.inv_det;
  l[2] = ((t.x[1] - t.x[0]) * (py - t.y[0]) - (px - t.x[0]) * (t.y[1] - t.y[0])) * t.inv_det;
  l[0] = 1 - l[1] - l[2];
  return l[0] >= -eps && l[1] >= -eps && l[2] >= -eps;
}

bool SurfaceSampler::sample(double x, double y, double* out) const {
  if (periodic_) {
    x = lo_x_ + std::fmod(std::fmod(x - lo_x_, lx_) + lx_, lx_);
    y = lo_y_ + std::fmod(std::fmod(y - lo_y_, ly_) + ly_, ly_);
  }
  int i = static_cast<int>(std::floor((x - bx0_) / binx_)),
      j = static_cast<int>(std::floor((y - by0_) / biny_));
  if (periodic_) {
    i = std::min(std::max(i, 0), nbx_ - 1);
    j = std::min(std::max(j, 0), nby_ - 1);
  } else if (i < 0 || j < 0 || i >= nbx_ || j >= nby_) {
    return false;
  }
  const std::size_t b =
      static_cast<std::size_t>(j) * static_cast<std::size_t>(nbx_) + static_cast<std::size_t>(i);
  bool found = false;
  double best = -1e300;
  double lbest[3] = {0, 0, 0};
  const Tri* tbest = nullptr;
  for (std::uint32_t k = bin_start_[b]; k < bin_start_[b + 1]; ++k) {
    const Tri& t = tris_[bin_items_[k]];
    // The point, or its periodic image that falls in the triangle's bounding box.
    const double shifts_x[3] = {0, lx_, -lx_}, shifts_y[3] = {0, ly_, -ly_};
    const int ns = periodic_ ? 3 : 1;
    for (int a = 0; a < ns; ++a) {
      const double qx = x + shifts_x[a];
      if (qx < t.xmin - 1e-9 || qx > t.xmax + 1e-9) continue;
      for (int c = 0; c < ns; ++c) {
        const double qy = y + shifts_y[c];
        if (qy < t.ymin - 1e-9 || qy > t.ymax + 1e-9) continue;
        double l[3];
        if (!inside(t, qx, qy, l)) continue;
        const auto& z = fields_[0];
        const double v = l[0] * z[static_cast<std::size_t>(t.v[0])] +
                         l[1] * z[static_cast<std::size_t>(t.v[1])] +
                         l[2] * z[static_cast<std::size_t>(t.v[2])];
        if (!found || v > best) {
          found = true;
          best = v;
          std::copy(l, l + 3, lbest);
          tbest = &t;
        }
      }
    }
  }
  if (!found) return false;
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    const auto& v = fields_[f];
    out[f] = lbest[0] * v[static_cast<std::size_t>(tbest->v[0])] +
             lbest[1] * v[static_cast<std::size_t>(tbest->v[1])] +
             lbest[2] * v[static_cast<std::size_t>(tbest->v[2])];
  }
  return true;
}

}  // namespace delam::compare
