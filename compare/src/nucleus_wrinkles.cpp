// The nucleus part of the wrinkle metrics (measure_wrinkles): the wrinkle each scenario nucleus
// grows beyond its end, found by a geodesic flood through the delaminated cells outside the
// nucleus zones, and which nuclei's wrinkles join.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <set>
#include <utility>
#include <vector>

#include "wrinkle_grid.hpp"

namespace delam::compare::detail {

namespace {

/// The margin of a nucleus zone, A: o.nucleus_margin_nm when >= 0, else measured as the
/// lateral halo, i.e. how far the delaminated region (h > threshold) extends sideways from the
/// middle of the nucleus centre line beyond its half width, plus one cell.
double zone_margin_A(const HeightField& f, const WrinkleOptions& o, const scenario::NucleusFrame& F,
                     double cell) {
  double margin = o.nucleus_margin_nm * scenario::kAngstromPerNm;
  if (!(margin < 0)) return margin;
  const Grid& g = f.grid;
  const double mx = F.x0 + 0.5 * F.length * F.ux, my = F.y0 + 0.5 * F.length * F.uy;
  double ext = 0;
  for (int side : {-1, 1}) {
    double sdist = 0;
    for (double d = 0; d < 2000; d += 0.5 * cell) {
      auto h = bilinear(g, f.h, mx - side * d * F.uy, my + side * d * F.ux);
      if (!h || *h <= o.threshold_A) break;
      sdist = d;
    }
    ext = std::max(ext, sdist);
  }
  return std::max(0.0, ext - F.half_width) + cell;
}

/// The nucleus zones: zone[q] = k + 1 for the cells of nucleus k's rectangle widened by its
/// margin sideways and backwards (not beyond its end), the lower k where zones overlap; 0
/// elsewhere (grid size). Sets base_x_A, base_y_A (the nucleus end `to`) and margin_nm of
/// w.nuclei[k].
std::vector<int> nucleus_zones(const HeightField& f, const scenario::Scenario& s,
                               const WrinkleOptions& o,
                               const std::vector<scenario::NucleusFrame>& frames, double cell,
                               WrinkleMetrics& w) {
  const Grid& g = f.grid;
  std::vector<int> zone(g.size(), 0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const scenario::NucleusFrame& F = frames[k];
    NucleusResult& R = w.nuclei[k];
    R.base_x_A = s.nuclei[k].to_A().x;
    R.base_y_A = s.nuclei[k].to_A().y;
    const double margin = zone_margin_A(f, o, F, cell);
    R.margin_nm = margin / 10;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        double ddx, ddy;
        g.delta(F.x0, F.y0, g.x(i), g.y(j), ddx, ddy);
        const double along = ddx * F.ux + ddy * F.uy, across = -ddx * F.uy + ddy * F.ux;
        if (along <= F.length && along >= -(F.half_width + margin) &&
            std::abs(across) <= F.half_width + margin && !zone[g.index(i, j)])
          zone[g.index(i, j)] = static_cast<int>(k) + 1;
      }
  }
  return zone;
}

/// Geodesic distance from the nucleus ends through the domain (delaminated cells outside every
/// zone): dist[q], A (infinity where unreached), and the nucleus it came from, owner[q] (-1).
struct Flood {
  std::vector<double> dist;
  std::vector<int> owner;
};

/// Dijkstra over the domain from seeds: domain cells within 2 cells of nucleus k's end (along)
/// and of its widened rectangle (across) that touch a zone; a seed starts at its straight
/// distance from the nucleus end. Steps are the physical neighbour distances (Topo::step).
Flood flood_from_nucleus_ends(const Topo& t, const std::vector<std::uint8_t>& delaminated,
                              const std::vector<int>& zone,
                              const std::vector<scenario::NucleusFrame>& frames, double cell,
                              const WrinkleMetrics& w) {
  const Grid& g = t.g;
  const std::size_t N = g.size();
  Flood fl{std::vector<double>(N, std::numeric_limits<double>::infinity()),
           std::vector<int>(N, -1)};
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const scenario::NucleusFrame& F = frames[k];
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t q = g.index(i, j);
        if (!delaminated[q] || zone[q]) continue;
        double ddx, ddy;
        g.delta(F.x0, F.y0, g.x(i), g.y(j), ddx, ddy);
        const double along = ddx * F.ux + ddy * F.uy, across = -ddx * F.uy + ddy * F.ux;
        if (along < F.length - 2 * cell || along > F.length + 2 * cell ||
            std::abs(across) >
                F.half_width + 2 * cell + w.nuclei[k].margin_nm * scenario::kAngstromPerNm)
          continue;
        bool touches = false;
        t.neighbours(i, j, [&](int a, int b, int) { touches = touches || zone[g.index(a, b)]; });
        if (!touches) continue;
        double bx, by;
        g.delta(w.nuclei[k].base_x_A, w.nuclei[k].base_y_A, g.x(i), g.y(j), bx, by);
        const double d0 = std::hypot(bx, by);
        if (d0 < fl.dist[q]) {
          fl.dist[q] = d0;
          fl.owner[q] = static_cast<int>(k);
          pq.push({d0, q});
        }
      }
  }
  while (!pq.empty()) {
    auto [d, q] = pq.top();
    pq.pop();
    if (d > fl.dist[q]) continue;
    const int i = static_cast<int>(q % static_cast<std::size_t>(g.nx)),
              j = static_cast<int>(q / static_cast<std::size_t>(g.nx));
    t.neighbours(i, j, [&](int a, int b, int dir) {
      const std::size_t r = g.index(a, b);
      if (!delaminated[r] || zone[r]) return;
      const double nd = d + t.step(dir);
      if (nd < fl.dist[r]) {
        fl.dist[r] = nd;
        fl.owner[r] = fl.owner[q];
        pq.push({nd, r});
      }
    });
  }
  return fl;
}

/// Connected components (8-neighbour) of the domain: comp[q] = component index, -1 outside the
/// domain (grid size); count = number of components.
struct Components {
  std::vector<int> comp;
  int count = 0;
};

Components domain_components(const Topo& t, const std::vector<std::uint8_t>& delaminated,
                             const std::vector<int>& zone) {
  const Grid& g = t.g;
  const std::size_t N = g.size();
  Components c{std::vector<int>(N, -1), 0};
  for (std::size_t q = 0; q < N; ++q) {
    if (!delaminated[q] || zone[q] || c.comp[q] >= 0) continue;
    std::vector<std::size_t> stack{q};
    c.comp[q] = c.count;
    while (!stack.empty()) {
      const std::size_t top = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(top % static_cast<std::size_t>(g.nx)),
                j = static_cast<int>(top / static_cast<std::size_t>(g.nx));
      t.neighbours(i, j, [&](int a, int b, int) {
        const std::size_t r = g.index(a, b);
        if (delaminated[r] && !zone[r] && c.comp[r] < 0) {
          c.comp[r] = c.count;
          stack.push_back(r);
        }
      });
    }
    ++c.count;
  }
  return c;
}

/// Records the cells each nucleus owns (w.nucleus_region, R.cells) and its tip: the owned cell
/// farthest (geodesically) from the base (R.grown, R.tip_*_A). Returns, per nucleus, the domain
/// components its wrinkle lies in.
std::vector<std::set<int>> record_wrinkle_cells(const Grid& g, const Flood& fl, const Components& c,
                                                WrinkleMetrics& w) {
  const std::size_t K = w.nuclei.size();
  std::vector<std::set<int>> comps_of(K);
  std::vector<double> tip_dist(K, -1);
  for (std::size_t q = 0; q < g.size(); ++q) {
    if (fl.owner[q] < 0) continue;
    const auto k = static_cast<std::size_t>(fl.owner[q]);
    comps_of[k].insert(c.comp[q]);
    w.nucleus_region[q] = fl.owner[q] + 1;
    NucleusResult& R = w.nuclei[k];
    ++R.cells;
    if (fl.dist[q] > tip_dist[k]) {
      R.grown = true;
      tip_dist[k] = fl.dist[q];
      R.tip_x_A = g.x(static_cast<int>(q % static_cast<std::size_t>(g.nx)));
      R.tip_y_A = g.y(static_cast<int>(q / static_cast<std::size_t>(g.nx)));
    }
  }
  return comps_of;
}

/// Which nucleus zones (their delaminated cells) each domain component touches (size c.count).
std::vector<std::set<int>> zones_touched(const Topo& t,
                                         const std::vector<std::uint8_t>& delaminated,
                                         const std::vector<int>& zone, const Components& c) {
  const Grid& g = t.g;
  std::vector<std::set<int>> touched(static_cast<std::size_t>(c.count));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t q = g.index(i, j);
      if (c.comp[q] < 0) continue;
      t.neighbours(i, j, [&](int a, int b, int) {
        const std::size_t r = g.index(a, b);
        if (zone[r] && delaminated[r])
          touched[static_cast<std::size_t>(c.comp[q])].insert(zone[r] - 1);
      });
    }
  return touched;
}

/// The tip's offset from the base in the nucleus frame: mu (along from -> to), nu (across, and
/// its sign), xi = |(mu, nu)|, nm; a nucleus without a grown wrinkle gets tip = base.
void tip_offsets(const Grid& g, const std::vector<scenario::NucleusFrame>& frames,
                 WrinkleMetrics& w) {
  for (std::size_t k = 0; k < frames.size(); ++k) {
    NucleusResult& R = w.nuclei[k];
    if (!R.grown) {
      R.tip_x_A = R.base_x_A;
      R.tip_y_A = R.base_y_A;
      continue;
    }
    double dx, dy;
    g.delta(R.base_x_A, R.base_y_A, R.tip_x_A, R.tip_y_A, dx, dy);
    R.mu_nm = (dx * frames[k].ux + dy * frames[k].uy) / 10;
    R.nu_signed_nm = (-dx * frames[k].uy + dy * frames[k].ux) / 10;
    R.nu_nm = std::abs(R.nu_signed_nm);
    R.xi_nm = std::hypot(R.mu_nm, R.nu_nm);
  }
}

/// Joined nuclei: two nuclei whose wrinkles share a domain component, or one's wrinkle touches
/// the other's zone (w.nuclei_joined_pairs); w.nuclei_joined when K >= 2 and all are connected.
void join_nuclei(const std::vector<std::set<int>>& comps_of,
                 const std::vector<std::set<int>>& touched, WrinkleMetrics& w) {
  const std::size_t K = comps_of.size();
  UnionFind nu(K);
  for (std::size_t a = 0; a < K; ++a)
    for (std::size_t b = a + 1; b < K; ++b) {
      bool joined = false;
      for (int c : comps_of[a])
        joined = joined || comps_of[b].count(c) ||
                 touched[static_cast<std::size_t>(c)].count(static_cast<int>(b));
      for (int c : comps_of[b])
        joined = joined || touched[static_cast<std::size_t>(c)].count(static_cast<int>(a));
      if (joined) {
        w.nuclei_joined_pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
        nu.unite(static_cast<int>(a), static_cast<int>(b));
      }
    }
  w.nuclei_joined = K >= 2;
  for (std::size_t k = 1; k < K; ++k)
    w.nuclei_joined = w.nuclei_joined && nu.find(0) == nu.find(static_cast<int>(k));
}

}  // namespace

void measure_nuclei(const HeightField& f, const scenario::Scenario& s, const WrinkleOptions& o,
                    const std::vector<std::uint8_t>& delaminated, WrinkleMetrics& w) {
  const Grid& g = f.grid;
  const Topo t{g};
  const std::size_t K = s.nuclei.size();
  w.nuclei.resize(K);
  w.nucleus_region.assign(g.size(), 0);
  if (K == 0) return;
  const double cell = std::max(g.dx, g.dy);
  std::vector<scenario::NucleusFrame> frames;
  for (const auto& n : s.nuclei) frames.push_back(n.frame_A());
  const std::vector<int> zone = nucleus_zones(f, s, o, frames, cell, w);
  const Flood fl = flood_from_nucleus_ends(t, delaminated, zone, frames, cell, w);
  const Components comps = domain_components(t, delaminated, zone);
  const auto comps_of = record_wrinkle_cells(g, fl, comps, w);
  const auto touched = zones_touched(t, delaminated, zone, comps);
  tip_offsets(g, frames, w);
  join_nuclei(comps_of, touched, w);
}

}  // namespace delam::compare::detail
