// The ridge graph of measure_wrinkles (see ridge_graph.hpp).
#include "ridge_graph.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>
#include <set>

namespace delam::compare::detail {

namespace {

/// Length of a cell path, A. Summing 1- and sqrt(2)-cell steps overestimates digital lines (a
/// staircase is longer than the line it draws, up to 8 %), so the positions are first smoothed
/// with a centred 5-cell moving average (shrinking at the ends, which stay fixed).
double path_length(const Topo& t, const std::vector<std::array<int, 2>>& cells) {
  const std::size_t n = cells.size();
  if (n < 2) return 0;
  std::vector<std::array<double, 2>> p(n);
  p[0] = {0, 0};
  for (std::size_t k = 1; k < n; ++k) {
    double dx, dy;
    t.delta(cells[k - 1][0], cells[k - 1][1], cells[k][0], cells[k][1], dx, dy);
    p[k] = {p[k - 1][0] + dx, p[k - 1][1] + dy};
  }
  double L = 0, px = p[0][0], py = p[0][1];
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t h = std::min<std::size_t>({2, k, n - 1 - k});
    double qx = 0, qy = 0;
    for (std::size_t m = k - h; m <= k + h; ++m) {
      qx += p[m][0];
      qy += p[m][1];
    }
    qx /= static_cast<double>(2 * h + 1);
    qy /= static_cast<double>(2 * h + 1);
    L += std::hypot(qx - px, qy - py);
    px = qx;
    py = qy;
  }
  return L;
}

}  // namespace

/// Zhang-Suen thinning (OpenCV ximgproc); periodic grids are padded with their wrapped copy so
/// that the skeleton is continuous across the seams.
std::vector<std::uint8_t> skeletonize(const Grid& g, const std::vector<std::uint8_t>& mask) {
  cv::Mat m(g.ny, g.nx, CV_8U);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) m.at<std::uint8_t>(j, i) = mask[g.index(i, j)] ? 255 : 0;
  const int pad = g.periodic ? std::min({32, g.nx - 1, g.ny - 1}) : 2;
  cv::Mat padded, thin;
  cv::copyMakeBorder(m, padded, pad, pad, pad, pad,
                     g.periodic ? cv::BORDER_WRAP : cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::ximgproc::thinning(padded, thin, cv::ximgproc::THINNING_GUOHALL);
  std::vector<std::uint8_t> out(g.size(), 0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      out[g.index(i, j)] = thin.at<std::uint8_t>(j + pad, i + pad) ? 1 : 0;
  return out;
}

/// Split the skeleton into segments between junctions (cells with >= 3 skeleton neighbours,
/// clustered), particle footprints and free ends; junctions with exactly two segments are
/// dissolved into one segment.
Graph build_graph(const Topo& t, const std::vector<std::uint8_t>& skel,
                  const std::vector<int>& near_particle) {
  const Grid& g = t.g;
  Graph G;
  std::vector<int> degree(g.size(), 0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (!skel[t.idx(i, j)]) continue;
      int d = 0;
      t.neighbours(i, j, [&](int a, int b, int) { d += skel[t.idx(a, b)] ? 1 : 0; });
      degree[t.idx(i, j)] = d;
    }
  // Junction clusters.
  std::vector<int> jnode(g.size(), -1);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = t.idx(i, j);
      if (!skel[k] || degree[k] < 3 || jnode[k] >= 0) continue;
      const int id = static_cast<int>(G.junctions.size());
      G.junctions.emplace_back();
      G.junction_particle.push_back(-1);
      std::vector<std::array<int, 2>> stack{{i, j}};
      jnode[k] = id;
      while (!stack.empty()) {
        auto [a, b] = stack.back();
        stack.pop_back();
        G.junctions[static_cast<std::size_t>(id)].push_back({a, b});
        if (near_particle[t.idx(a, b)] >= 0)
          G.junction_particle[static_cast<std::size_t>(id)] = near_particle[t.idx(a, b)];
        t.neighbours(a, b, [&](int c, int d, int) {
          const std::size_t q = t.idx(c, d);
          if (skel[q] && degree[q] >= 3 && jnode[q] < 0) {
            jnode[q] = id;
            stack.push_back({c, d});
          }
        });
      }
    }
  // Segments: connected runs of the other skeleton cells.
  std::vector<int> seg(g.size(), -1);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = t.idx(i, j);
      if (!skel[k] || jnode[k] >= 0 || seg[k] >= 0) continue;
      const int id = static_cast<int>(G.segments.size());
      std::vector<std::array<int, 2>> members;
      std::vector<std::array<int, 2>> stack{{i, j}};
      seg[k] = id;
      while (!stack.empty()) {
        auto c = stack.back();
        stack.pop_back();
        members.push_back(c);
        t.neighbours(c[0], c[1], [&](int a, int b, int) {
          const std::size_t q = t.idx(a, b);
          if (skel[q] && jnode[q] < 0 && seg[q] < 0) {
            seg[q] = id;
            stack.push_back({a, b});
          }
        });
      }
      // Order the cells: start at a cell with one in-segment neighbour (else it is a loop).
      auto inseg_neighbours = [&](const std::array<int, 2>& c) {
        int n = 0;
        t.neighbours(c[0], c[1], [&](int a, int b, int) { n += seg[t.idx(a, b)] == id ? 1 : 0; });
        return n;
      };
      std::array<int, 2> start = members[0];
      bool loop = true;
      for (const auto& c : members)
        if (inseg_neighbours(c) <= 1) {
          start = c;
          loop = false;
          break;
        }
      Segment S;
      S.loop = loop && members.size() > 2;
      std::set<std::size_t> used;
      std::array<int, 2> cur = start;
      used.insert(t.idx(cur[0], cur[1]));
      S.cells.push_back(cur);
      while (true) {
        // Prefer 4-neighbours (staircases), then diagonals.
        int best = -1, bi = 0, bj = 0;
        t.neighbours(cur[0], cur[1], [&](int a, int b, int dir) {
          const std::size_t q = t.idx(a, b);
          if (seg[q] != id || used.count(q)) return;
          const int rank = (dir % 2 == 0) ? 0 : 1;
          if (best < 0 || rank < best) {
            best = rank;
            bi = a;
            bj = b;
          }
        });
        if (best < 0) break;
        cur = {bi, bj};
        used.insert(t.idx(bi, bj));
        S.cells.push_back(cur);
      }
      // Cells a staircase left out of the walk: append at the nearer end (rare, 1-cell spurs).
      G.segments.push_back(std::move(S));
    }
  // Attach ends to junctions / particles.
  for (Segment& S : G.segments) {
    for (int e = 0; e < 2; ++e) {
      const auto& c = e == 0 ? S.cells.front() : S.cells.back();
      if (S.loop) break;
      int node = -1;
      t.neighbours(c[0], c[1], [&](int a, int b, int) {
        const int n = jnode[t.idx(a, b)];
        if (n >= 0 && node < 0) node = n;
      });
      // A single-cell segment touching two junctions: its second end takes the other one.
      if (e == 1 && S.cells.size() == 1) {
        node = -1;
        t.neighbours(c[0], c[1], [&](int a, int b, int) {
          const int n = jnode[t.idx(a, b)];
          if (n >= 0 && n != S.node[0] && node < 0) node = n;
        });
      }
      S.node[static_cast<std::size_t>(e)] = node;
      if (node >= 0 && G.junction_particle[static_cast<std::size_t>(node)] >= 0)
        S.particle[static_cast<std::size_t>(e)] =
            G.junction_particle[static_cast<std::size_t>(node)];
      else if (node < 0)
        S.particle[static_cast<std::size_t>(e)] = near_particle[t.idx(c[0], c[1])];
    }
  }
  return G;
}

/// Merge segments through junctions that join exactly two of them (thinning staircases).
void dissolve_two_way_junctions(const Topo& t, Graph& G) {
  bool changed = true;
  while (changed) {
    changed = false;
    std::vector<std::vector<std::pair<int, int>>> at(G.junctions.size());  // (segment, end)
    for (std::size_t s = 0; s < G.segments.size(); ++s)
      for (int e = 0; e < 2; ++e)
        if (G.segments[s].node[static_cast<std::size_t>(e)] >= 0)
          at[static_cast<std::size_t>(G.segments[s].node[static_cast<std::size_t>(e)])].push_back(
              {static_cast<int>(s), e});
    for (std::size_t n = 0; n < at.size(); ++n) {
      if (at[n].size() != 2 || G.junction_particle[n] >= 0) continue;
      auto [sa, ea] = at[n][0];
      auto [sb, eb] = at[n][1];
      if (sa == sb) {
        // A loop through one junction: close it.
        Segment& S = G.segments[static_cast<std::size_t>(sa)];
        S.node = {-1, -1};
        S.loop = true;
        for (const auto& c : G.junctions[n]) S.cells.push_back(c);
        G.junctions[n].clear();
        changed = true;
        break;
      }
      Segment A = G.segments[static_cast<std::size_t>(sa)],
              B = G.segments[static_cast<std::size_t>(sb)];
      if (ea == 0) {
        std::reverse(A.cells.begin(), A.cells.end());
        std::swap(A.node[0], A.node[1]);
        std::swap(A.particle[0], A.particle[1]);
      }
      if (eb == 1) {
        std::reverse(B.cells.begin(), B.cells.end());
        std::swap(B.node[0], B.node[1]);
        std::swap(B.particle[0], B.particle[1]);
      }
      // Junction cells ordered from A's end towards B's start (nearest first).
      std::vector<std::array<int, 2>> jc = G.junctions[n];
      const auto a_end = A.cells.back();
      std::sort(jc.begin(), jc.end(), [&](const auto& p, const auto& q) {
        double x1, y1, x2, y2;
        t.delta(a_end[0], a_end[1], p[0], p[1], x1, y1);
        t.delta(a_end[0], a_end[1], q[0], q[1], x2, y2);
        return x1 * x1 + y1 * y1 < x2 * x2 + y2 * y2;
      });
      Segment M;
      M.cells = A.cells;
      M.cells.insert(M.cells.end(), jc.begin(), jc.end());
      M.cells.insert(M.cells.end(), B.cells.begin(), B.cells.end());
      M.node = {A.node[0], B.node[1]};
      M.particle = {A.particle[0], B.particle[1]};
      G.junctions[n].clear();
      const int lo = std::min(sa, sb), hi = std::max(sa, sb);
      G.segments[static_cast<std::size_t>(lo)] = std::move(M);
      G.segments.erase(G.segments.begin() + hi);
      changed = true;
      break;
    }
  }
}

/// Junction-terminated ends get the step to the junction's nearest cell (chains add up).
double segment_length(const Topo& t, const Graph& G, const Segment& S) {
  double L = path_length(t, S.cells);
  if (S.loop && S.cells.size() > 2) {
    double dx, dy;
    t.delta(S.cells.back()[0], S.cells.back()[1], S.cells.front()[0], S.cells.front()[1], dx, dy);
    L += std::hypot(dx, dy);
  }
  for (int e = 0; e < 2; ++e) {
    const int n = S.node[static_cast<std::size_t>(e)];
    if (n < 0 || G.junctions[static_cast<std::size_t>(n)].empty()) continue;
    const auto& c = e == 0 ? S.cells.front() : S.cells.back();
    double best = 1e300;
    for (const auto& q : G.junctions[static_cast<std::size_t>(n)]) {
      double dx, dy;
      t.delta(c[0], c[1], q[0], q[1], dx, dy);
      best = std::min(best, std::hypot(dx, dy));
    }
    L += best;
  }
  return L;
}

}  // namespace delam::compare::detail
