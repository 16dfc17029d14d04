#include "delam/compare/wrinkles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>

#include "ridge_graph.hpp"
#include "wrinkle_grid.hpp"

namespace delam::compare {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using detail::build_graph;
using detail::dissolve_two_way_junctions;
using detail::Graph;
using detail::Segment;
using detail::segment_length;
using detail::skeletonize;
using detail::Topo;
using detail::UnionFind;

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Positions of the cells along a ridge, unwrapped to be continuous, A.
std::vector<std::array<double, 2>> unwrapped_positions(
    const Topo& t, const std::vector<std::array<int, 2>>& cells) {
  std::vector<std::array<double, 2>> p;
  p.reserve(cells.size());
  p.push_back({t.g.x(cells[0][0]), t.g.y(cells[0][1])});
  for (std::size_t k = 1; k < cells.size(); ++k) {
    double dx, dy;
    t.delta(cells[k - 1][0], cells[k - 1][1], cells[k][0], cells[k][1], dx, dy);
    p.push_back({p.back()[0] + dx, p.back()[1] + dy});
  }
  return p;
}

/// Cross-sections perpendicular to a ridge at its cells, sampled exactly on the sheet's
/// triangulation: the crest height (peak within 1.5 cells of the skeleton) and the FWHM (full
/// width at half that peak, relative to h = 0), A.
struct Sections {
  std::vector<double> peaks, widths;
};

Sections cross_sections(const HeightField& f, const std::vector<std::array<double, 2>>& p) {
  const Grid& g = f.grid;
  const double cell = std::max(g.dx, g.dy), fine = 0.1 * std::min(g.dx, g.dy),
               ds = 0.25 * std::min(g.dx, g.dy);
  const double reach = 150.0;  // A
  Sections out;
  const std::size_t n = p.size();
  const std::size_t skip = n > 6 ? 2 : 0;
  for (std::size_t k = skip; k + skip < n; ++k) {
    const std::size_t a = k >= 3 ? k - 3 : 0, b = std::min(n - 1, k + 3);
    double tx = p[b][0] - p[a][0], ty = p[b][1] - p[a][1];
    const double tl = std::hypot(tx, ty);
    if (tl == 0) continue;
    tx /= tl;
    ty /= tl;
    const double nx = -ty, ny = tx;
    auto h_at = [&](double s, double& v) { return f.at(p[k][0] + s * nx, p[k][1] + s * ny, v); };
    double peak = -1e300, s_peak = 0, v;
    for (double s = -1.5 * cell; s <= 1.5 * cell + 1e-9; s += fine)
      if (h_at(s, v) && v > peak) {
        peak = v;
        s_peak = s;
      }
    if (peak == -1e300) continue;
    out.peaks.push_back(peak);
    if (!(peak > 0)) continue;
    const double half = 0.5 * peak;
    double edge[2] = {0, 0};
    bool ok = true;
    for (int side = 0; side < 2 && ok; ++side) {
      const double dir = side == 0 ? -1 : 1;
      double prev_s = s_peak, prev_v = peak;
      bool found = false;
      for (double s = s_peak + dir * ds; std::abs(s - s_peak) <= reach; s += dir * ds) {
        if (!h_at(s, v)) break;
        if (v < half) {
          edge[side] = prev_s + (s - prev_s) * (prev_v - half) / (prev_v - v);
          found = true;
          break;
        }
        prev_s = s;
        prev_v = v;
      }
      ok = found;
    }
    if (ok) out.widths.push_back(edge[1] - edge[0]);
  }
  return out;
}

/// Thinning does not end a free branch where the medial axis ends (Zhang-Suen erodes the rounded
/// end, Guo-Hall may run on towards the boundary). The medial axis ends where the distance left
/// to the mask boundary along the ridge equals the ridge's half-width: march from the end cell
/// along the end tangent to where h falls below the threshold (exit distance e), measure the
/// threshold half-width w of the cross-section there, and correct the length by e - w (either
/// sign). p: unwrapped positions, end 0 = front, 1 = back. A.
double free_end_extension(const HeightField& f, double threshold,
                          const std::vector<std::array<double, 2>>& p, int end,
                          std::array<double, 2>& tip, const std::vector<int>& footprint,
                          int& reaches) {
  const Grid& g = f.grid;
  const std::size_t n = p.size();
  const auto& e = end == 0 ? p.front() : p.back();
  const auto& in = end == 0 ? p[std::min<std::size_t>(n - 1, 3)] : p[n >= 4 ? n - 4 : 0];
  tip = e;
  double tx = e[0] - in[0], ty = e[1] - in[1];
  const double tl = std::hypot(tx, ty);
  if (tl == 0) return 0;
  tx /= tl;
  ty /= tl;
  const double ds = 0.1 * std::min(g.dx, g.dy), reach = 200.0;
  auto above = [&](double x, double y) {
    auto h = bilinear(g, f.h, x, y);
    return h && *h > threshold;
  };
  // A free end that runs on, inside the delaminated region, into a particle footprint belongs
  // to that particle (thinning leaves gaps where a ridge meets a particle's tent).
  reaches = -1;
  double exit = 0;
  for (double s = 0; s < reach; s += ds) {
    const double x = e[0] + s * tx, y = e[1] + s * ty;
    if (!above(x, y)) break;
    int ci = static_cast<int>(std::lround((x - g.x0) / g.dx)),
        cj = static_cast<int>(std::lround((y - g.y0) / g.dy));
    if (g.wrap(ci, cj) && footprint[g.index(ci, cj)] >= 0) {
      reaches = footprint[g.index(ci, cj)];
      return 0;
    }
    exit = s;
  }
  double width = 0;
  for (int side : {-1, 1}) {
    double d = 0;
    for (double s = 0; s < reach; s += ds) {
      if (!above(e[0] - side * s * ty, e[1] + side * s * tx)) break;
      d = s;
    }
    width += d;
  }
  // Never trim more than the branch's own end segment.
  const double ext = std::max(exit - 0.5 * width, -0.9 * tl);
  tip = {e[0] + ext * tx, e[1] + ext * ty};
  return ext;
}

double principal_angle(const std::vector<std::array<double, 2>>& p) {
  double mx = 0, my = 0;
  for (const auto& q : p) {
    mx += q[0];
    my += q[1];
  }
  mx /= static_cast<double>(p.size());
  my /= static_cast<double>(p.size());
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& q : p) {
    sxx += (q[0] - mx) * (q[0] - mx);
    syy += (q[1] - my) * (q[1] - my);
    sxy += (q[0] - mx) * (q[1] - my);
  }
  double a = 0.5 * std::atan2(2 * sxy, sxx - syy) * 180.0 / M_PI;
  if (a < 0) a += 180;
  if (a >= 180) a -= 180;
  return a;
}

/// Particle caps: 1 for the cells within R of a particle centre (in-plane, minimum image), else
/// 0 (grid size).
std::vector<std::uint8_t> particle_caps(const Grid& g, const scenario::Scenario& s) {
  std::vector<std::uint8_t> caps(g.size(), 0);
  for (const auto& part : s.particles) {
    const double R = part.radius_A(), cx = part.center_A().x, cy = part.center_A().y;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        double dx, dy;
        g.delta(cx, cy, g.x(i), g.y(j), dx, dy);
        if (dx * dx + dy * dy <= R * R) caps[g.index(i, j)] = 1;
      }
  }
  return caps;
}

/// The delaminated cells: returns full[q] = 1 where h > threshold_A, caps included (NaN cells
/// 0; grid size). Sets w.max_height_A (over the valid cells, NaN when none), w.delaminated (full
/// outside the caps), w.delaminated_fraction (of the valid cells outside the caps) and
/// w.delaminated_area_nm2. Needs w.caps.
std::vector<std::uint8_t> delaminated_cells(const HeightField& f, double threshold_A,
                                            WrinkleMetrics& w) {
  const Grid& g = f.grid;
  const std::size_t N = g.size();
  std::vector<std::uint8_t> full(N, 0);
  w.delaminated.assign(N, 0);
  std::size_t sheet_cells = 0, delam_cells = 0;
  w.max_height_A = kNaN;
  for (std::size_t k = 0; k < N; ++k) {
    const double h = f.h[k];
    if (std::isnan(h)) continue;
    if (std::isnan(w.max_height_A) || h > w.max_height_A) w.max_height_A = h;
    full[k] = h > threshold_A ? 1 : 0;
    if (w.caps[k]) continue;
    ++sheet_cells;
    if (full[k]) {
      w.delaminated[k] = 1;
      ++delam_cells;
    }
  }
  w.delaminated_fraction =
      sheet_cells ? static_cast<double>(delam_cells) / static_cast<double>(sheet_cells) : 0;
  w.delaminated_area_nm2 = static_cast<double>(delam_cells) * g.cell_area() / 100.0;
  return full;
}

/// The particles' mean centre (w.center_x_A, w.center_y_A; 0 without particles) and the
/// height there (w.center_height_A, NaN off the sheet), A.
void particles_centre(const HeightField& f, const scenario::Scenario& s, WrinkleMetrics& w) {
  if (!s.particles.empty()) {
    for (const auto& p : s.particles) {
      w.center_x_A += p.center_A().x;
      w.center_y_A += p.center_A().y;
    }
    w.center_x_A /= static_cast<double>(s.particles.size());
    w.center_y_A /= static_cast<double>(s.particles.size());
  }
  double hc;
  w.center_height_A = f.at(w.center_x_A, w.center_y_A, hc) ? hc : kNaN;
}

/// Footprints of the particles for the skeleton (grid size, particle index or -1, the lowest
/// index where footprints overlap): cut = within R + 1 cell (skeleton removed there), attach =
/// within 1.5 cells beyond (a branch ending there is attached to the particle).
struct Footprints {
  std::vector<int> cut, attach;
};

Footprints particle_footprints(const Grid& g, const scenario::Scenario& s, double cell) {
  Footprints fp{std::vector<int>(g.size(), -1), std::vector<int>(g.size(), -1)};
  for (std::size_t p = 0; p < s.particles.size(); ++p) {
    const double R = s.particles[p].radius_A(), cx = s.particles[p].center_A().x,
                 cy = s.particles[p].center_A().y;
    const double r_cut = R + cell, r_attach = r_cut + 1.5 * cell;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        double dx, dy;
        g.delta(cx, cy, g.x(i), g.y(j), dx, dy);
        const double r = std::hypot(dx, dy);
        const std::size_t k = g.index(i, j);
        if (r <= r_cut && fp.cut[k] < 0) fp.cut[k] = static_cast<int>(p);
        if (r <= r_attach && fp.attach[k] < 0) fp.attach[k] = static_cast<int>(p);
      }
  }
  return fp;
}

/// The ridge graph: the skeleton of the whole delaminated region (caps included, so that
/// branches run into the particles), cut at the footprints, split into segments; short (below
/// min_length_A) spurs, loops, self-stubs and fragments, and junctions left with no segment, are
/// pruned until stable (at most 50 passes).
Graph pruned_ridge_graph(const Topo& t, const std::vector<std::uint8_t>& full, const Footprints& fp,
                         double min_length_A) {
  std::vector<std::uint8_t> skel = skeletonize(t.g, full);
  for (std::size_t k = 0; k < skel.size(); ++k)
    if (fp.cut[k] >= 0) skel[k] = 0;
  Graph G;
  for (int pass = 0; pass < 50; ++pass) {
    G = build_graph(t, skel, fp.attach);
    dissolve_two_way_junctions(t, G);
    bool pruned = false;
    for (const Segment& S : G.segments) {
      const bool free0 = S.node[0] < 0 && S.particle[0] < 0,
                 free1 = S.node[1] < 0 && S.particle[1] < 0;
      // Short pieces that join nothing new: spurs, loops, and stubs from a particle back to itself.
      const bool self = S.particle[0] >= 0 && S.particle[0] == S.particle[1];
      const bool same_junction = S.node[0] >= 0 && S.node[0] == S.node[1];
      if (!(S.loop || free0 || free1 || self || same_junction)) continue;
      if (segment_length(t, G, S) >= min_length_A) continue;
      for (const auto& c : S.cells) skel[t.idx(c[0], c[1])] = 0;
      pruned = true;
    }
    // Junction cells of junctions left with no segment are debris.
    std::vector<int> uses(G.junctions.size(), 0);
    for (const Segment& S : G.segments)
      for (int n : S.node)
        if (n >= 0) ++uses[static_cast<std::size_t>(n)];
    for (std::size_t n = 0; n < G.junctions.size(); ++n)
      if (uses[n] == 0 && !G.junctions[n].empty()) {
        for (const auto& c : G.junctions[n]) skel[t.idx(c[0], c[1])] = 0;
        pruned = true;
      }
    if (!pruned) break;
  }
  return G;
}

/// One ridge from its graph segment: length (free ends extended to where the medial axis ends;
/// a free end that runs into a footprint is attached to that particle, updating S.particle),
/// crest heights (max and mean of the cross-section peaks, else of the skeleton cells), median
/// FWHM and principal angle. Lengths nm, heights A.
Ridge measure_ridge(const HeightField& f, const Topo& t, const Graph& G, Segment& S,
                    double threshold_A, const std::vector<int>& cut) {
  Ridge r;
  r.cells = S.cells;
  r.loop = S.loop;
  r.junction = S.node;
  r.particle = S.particle;
  const auto pos = unwrapped_positions(t, S.cells);
  double length = segment_length(t, G, S);
  r.start_A = pos.front();
  r.end_A = pos.back();
  if (!S.loop) {
    std::array<double, 2>* ends[2] = {&r.start_A, &r.end_A};
    for (int e = 0; e < 2; ++e) {
      if (S.node[static_cast<std::size_t>(e)] >= 0 || S.particle[static_cast<std::size_t>(e)] >= 0)
        continue;
      int reaches = -1;
      length += free_end_extension(f, threshold_A, pos, e, *ends[e], cut, reaches);
      if (reaches >= 0) S.particle[static_cast<std::size_t>(e)] = reaches;
    }
    r.particle = S.particle;
  }
  r.length_nm = length / 10.0;
  double hmax = -1e300, hsum = 0;
  for (const auto& c : S.cells) {
    const double h = f.h[t.idx(c[0], c[1])];
    hmax = std::max(hmax, h);
    hsum += h;
  }
  const Sections sec = cross_sections(f, pos);
  for (double pk : sec.peaks) hmax = std::max(hmax, pk);
  r.max_height_A = hmax;
  if (sec.peaks.empty()) {
    r.mean_height_A = hsum / static_cast<double>(S.cells.size());
  } else {
    double psum = 0;
    for (double pk : sec.peaks) psum += pk;
    r.mean_height_A = psum / static_cast<double>(sec.peaks.size());
  }
  r.fwhm_samples = static_cast<int>(sec.widths.size());
  r.fwhm_nm = median(sec.widths) / 10.0;
  r.angle_deg = principal_angle(pos);
  return r;
}

/// Every segment of G as a ridge (w.ridges, in segment order), the labelled skeleton
/// (w.skeleton: ridge index + 1, -1 on junctions, 0 elsewhere; grid size) and the ridge ends on
/// each particle (w.ridges_per_particle). Updates the segments' particle ends (measure_ridge).
void measure_ridges(const HeightField& f, const Topo& t, Graph& G, double threshold_A,
                    const std::vector<int>& cut, std::size_t particles, WrinkleMetrics& w) {
  w.skeleton.assign(t.g.size(), 0);
  for (const auto& J : G.junctions)
    for (const auto& c : J) w.skeleton[t.idx(c[0], c[1])] = -1;
  w.ridges_per_particle.assign(particles, 0);
  for (Segment& S : G.segments) {
    Ridge r = measure_ridge(f, t, G, S, threshold_A, cut);
    for (int e = 0; e < 2; ++e) {
      const int p = S.particle[static_cast<std::size_t>(e)];
      if (p >= 0) ++w.ridges_per_particle[static_cast<std::size_t>(p)];
    }
    const int idx = static_cast<int>(w.ridges.size()) + 1;
    for (const auto& c : S.cells) w.skeleton[t.idx(c[0], c[1])] = idx;
    w.ridges.push_back(std::move(r));
  }
}

/// The joined particle pairs (w.joined_pairs, sorted, a < b): two particles are joined when one
/// ridge runs between them, when their ridges (or junctions) reach one junction component (the
/// junctions linked by ridges, particles as terminals), or when their footprints touch (centre
/// distance <= R_a + R_b + 2 cells) through the delaminated region (h > threshold_A all along
/// the centre line, sampled every quarter cell).
void join_particles(const HeightField& f, const scenario::Scenario& s, const Graph& G, double cell,
                    double threshold_A, WrinkleMetrics& w) {
  const Grid& g = f.grid;
  UnionFind uf(G.junctions.size());
  std::set<std::array<int, 2>> pairs;
  for (const Segment& S : G.segments) {
    const int n0 = S.node[0], n1 = S.node[1], p0 = S.particle[0], p1 = S.particle[1];
    if (n0 >= 0 && n1 >= 0) uf.unite(n0, n1);
    if (p0 >= 0 && p1 >= 0 && p0 != p1 && n0 < 0 && n1 < 0)
      pairs.insert({std::min(p0, p1), std::max(p0, p1)});
  }
  // A particle is connected to the junction components its ridges (or its junctions) reach.
  std::vector<std::set<int>> particle_nodes(s.particles.size());
  for (const Segment& S : G.segments)
    for (int e = 0; e < 2; ++e) {
      const int p = S.particle[static_cast<std::size_t>(e)],
                other = S.node[static_cast<std::size_t>(1 - e)];
      const int own = S.node[static_cast<std::size_t>(e)];
      if (p < 0) continue;
      if (own >= 0) particle_nodes[static_cast<std::size_t>(p)].insert(uf.find(own));
      if (other >= 0) particle_nodes[static_cast<std::size_t>(p)].insert(uf.find(other));
    }
  for (std::size_t a = 0; a < s.particles.size(); ++a)
    for (std::size_t b = a + 1; b < s.particles.size(); ++b)
      for (int c : particle_nodes[a])
        if (particle_nodes[b].count(c)) pairs.insert({static_cast<int>(a), static_cast<int>(b)});
  // Footprints that touch through the delaminated region join their particles directly.
  for (std::size_t a = 0; a < s.particles.size(); ++a)
    for (std::size_t b = a + 1; b < s.particles.size(); ++b) {
      const auto& A = s.particles[a];
      const auto& B = s.particles[b];
      const scenario::Vec2 ca = A.center_A(), cb = B.center_A();
      double dx, dy;
      g.delta(ca.x, ca.y, cb.x, cb.y, dx, dy);
      const double d = std::hypot(dx, dy);
      // (d_a + d_b) / 2 in A, summed before the conversion as it always was (bit for bit).
      if (d > (A.diameter_nm + B.diameter_nm) * 5.0 + 2 * cell) continue;
      bool inside = true;
      for (double u = 0; u <= 1.0 && inside; u += 0.25 * cell / std::max(d, 1e-9)) {
        double h;
        inside = f.at(ca.x + u * dx, ca.y + u * dy, h) && h > threshold_A;
      }
      if (inside) pairs.insert({static_cast<int>(a), static_cast<int>(b)});
    }
  w.joined_pairs.assign(pairs.begin(), pairs.end());
}

}  // namespace

WrinkleMetrics measure_wrinkles(const HeightField& f, const scenario::Scenario& s,
                                const WrinkleOptions& o) {
  const Grid& g = f.grid;
  const Topo t{g};
  const double cell = std::max(g.dx, g.dy);
  WrinkleMetrics w;
  w.threshold_A = o.threshold_A;
  w.caps = particle_caps(g, s);
  const std::vector<std::uint8_t> full = delaminated_cells(f, o.threshold_A, w);
  particles_centre(f, s, w);
  const Footprints fp = particle_footprints(g, s, cell);
  Graph G = pruned_ridge_graph(t, full, fp, o.min_ridge_length_nm * scenario::kAngstromPerNm);
  measure_ridges(f, t, G, o.threshold_A, fp.cut, s.particles.size(), w);
  join_particles(f, s, G, cell, o.threshold_A, w);
  detail::measure_nuclei(f, s, o, full, w);
  return w;
}

}  // namespace delam::compare
