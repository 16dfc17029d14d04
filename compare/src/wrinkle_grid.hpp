// Internal to delam_compare: the grid topology and union-find shared by the ridge analysis
// (wrinkles.cpp) and the nucleus analysis (nucleus_wrinkles.cpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include "delam/compare/wrinkles.hpp"

namespace delam::compare::detail {

/// The 8 neighbour directions of a cell, counter-clockwise from +x.
inline constexpr int kDi[8] = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr int kDj[8] = {0, 1, 1, 1, 0, -1, -1, -1};

/// Grid topology helpers: neighbours with wrap on periodic grids.
struct Topo {
  const Grid& g;
  template <class F>
  void neighbours(int i, int j, F&& f) const {
    for (int k = 0; k < 8; ++k) {
      int ni = i + kDi[k], nj = j + kDj[k];
      if (!g.wrap(ni, nj)) continue;
      f(ni, nj, k);
    }
  }
  std::size_t idx(int i, int j) const { return g.index(i, j); }
  /// Physical step between neighbouring cells along direction k, A.
  double step(int k) const { return std::hypot(kDi[k] * g.dx, kDj[k] * g.dy); }
  /// Displacement from cell a to cell b (minimum image), A.
  void delta(int ai, int aj, int bi, int bj, double& dx, double& dy) const {
    int di = bi - ai, dj = bj - aj;
    if (g.periodic) {
      di -= g.nx * static_cast<int>(std::lround(static_cast<double>(di) / g.nx));
      dj -= g.ny * static_cast<int>(std::lround(static_cast<double>(dj) / g.ny));
    }
    dx = di * g.dx;
    dy = dj * g.dy;
  }
};

/// Disjoint sets over 0..n-1 (path compression).
struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int a) {
    return p[static_cast<std::size_t>(a)] == a
               ? a
               : p[static_cast<std::size_t>(a)] = find(p[static_cast<std::size_t>(a)]);
  }
  void unite(int a, int b) { p[static_cast<std::size_t>(find(a))] = find(b); }
};

/// The nucleus part of measure_wrinkles: for every scenario nucleus, the wrinkle grown beyond its
/// end (w.nuclei: tip, mu, nu, xi, cells), the cells each wrinkle owns (w.nucleus_region, 1-based
/// nucleus index, 0 = none) and which nuclei's wrinkles are joined (w.nuclei_joined_pairs,
/// w.nuclei_joined). delaminated: h > threshold per cell, caps included (grid size).
void measure_nuclei(const HeightField& f, const scenario::Scenario& s, const WrinkleOptions& o,
                    const std::vector<std::uint8_t>& delaminated, WrinkleMetrics& w);

}  // namespace delam::compare::detail
