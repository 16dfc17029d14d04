#include "delam/compare/profiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "delam/common/error.hpp"

namespace delam::compare {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

ProfileLine line_from_points_nm(const std::string& name, double x0, double y0, double x1,
                                double y1) {
  const double dx = (x1 - x0) * scenario::kAngstromPerNm, dy = (y1 - y0) * scenario::kAngstromPerNm;
  const double L = std::hypot(dx, dy);
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
    throw Error(fmt::format("profile line {} = {}, {}, {}, {}: the end points must be finite (nm)",
                            name, x0, y0, x1, y1));
  if (!(L > 0)) throw Error(fmt::format("profile line {}: the two points coincide", name));
  return {name,
          (x0 + x1) / 2 * scenario::kAngstromPerNm,
          (y0 + y1) / 2 * scenario::kAngstromPerNm,
          dx / L,
          dy / L,
          L / 2};
}

ProfileLine span_grid(ProfileLine l, const Grid& g) {
  if (g.periodic) {
    // One period along the line's dominant axis.
    l.half = 0.5 * (std::abs(l.ux) >= std::abs(l.uy) ? g.period_x() / std::abs(l.ux)
                                                     : g.period_y() / std::abs(l.uy));
    return l;
  }
  const double xmin = g.x0, xmax = g.x(g.nx - 1), ymin = g.y0, ymax = g.y(g.ny - 1);
  // The largest symmetric half-length that stays inside the rectangle on both sides.
  double half = 1e300;
  auto limit = [&](double c, double u, double lo, double hi) {
    if (std::abs(u) < 1e-12) return;
    half = std::min(half, std::min((hi - c) / std::abs(u), (c - lo) / std::abs(u)));
  };
  limit(l.cx, l.ux, xmin, xmax);
  limit(l.cy, l.uy, ymin, ymax);
  l.half = std::max(0.0, half);
  return l;
}

std::vector<ProfileLine> default_profile_lines(const scenario::Scenario& s, const Grid& g,
                                               std::optional<std::pair<int, int>> pair) {
  std::vector<ProfileLine> out;
  const auto& P = s.particles;
  if (pair) {
    const auto [i, j] = *pair;
    if (i < 0 || j < 0 || i >= static_cast<int>(P.size()) || j >= static_cast<int>(P.size()) ||
        i == j)
      throw Error(fmt::format("--pair {},{}: the scenario has {} particle(s) (indices 0..{})", i, j,
                              P.size(), static_cast<int>(P.size()) - 1));
  }
  if (P.size() >= 2 || pair) {
    const auto [i, j] = pair.value_or(std::pair<int, int>{0, 1});
    const auto& a = P[static_cast<std::size_t>(i)];
    const auto& b = P[static_cast<std::size_t>(j)];
    double dx = (b.center_nm.x - a.center_nm.x) * scenario::kAngstromPerNm,
           dy = (b.center_nm.y - a.center_nm.y) * scenario::kAngstromPerNm;
    if (g.periodic) {
      dx -= g.period_x() * std::round(dx / g.period_x());
      dy -= g.period_y() * std::round(dy / g.period_y());
    }
    const double L = std::hypot(dx, dy);
    const double cx = a.center_A().x + dx / 2, cy = a.center_A().y + dy / 2;
    out.push_back(span_grid({fmt::format("parallel_{}_{}", i, j), cx, cy, dx / L, dy / L, 0}, g));
    out.push_back(
        span_grid({fmt::format("perpendicular_{}_{}", i, j), cx, cy, -dy / L, dx / L, 0}, g));
  } else if (P.size() == 1) {
    const double cx = P[0].center_A().x, cy = P[0].center_A().y;
    out.push_back(span_grid({"x_through_particle_0", cx, cy, 1, 0, 0}, g));
    out.push_back(span_grid({"y_through_particle_0", cx, cy, 0, 1, 0}, g));
  } else {
    out.push_back(span_grid({"x_axis", 0, 0, 1, 0, 0}, g));
    out.push_back(span_grid({"y_axis", 0, 0, 0, 1, 0}, g));
  }
  return out;
}

Profile sample_profile(const HeightField& f, const ProfileLine& line, double step) {
  Profile p;
  p.line = line;
  const int n = static_cast<int>(std::floor(line.half / step + 1e-9));
  for (int k = -n; k <= n; ++k) {
    const double s = k * step, x = line.cx + s * line.ux, y = line.cy + s * line.uy;
    double h = kNaN, tr = kNaN;
    if (!f.at(x, y, h, &tr)) {
      h = kNaN;
      tr = kNaN;
    }
    p.s_nm.push_back(s / 10);
    p.x_nm.push_back(x / 10);
    p.y_nm.push_back(y / 10);
    p.h_A.push_back(h);
    p.trace_GPa.push_back(tr);
  }
  return p;
}

StressSummary summarize_stress(const HeightField& f, const WrinkleMetrics& w, double step) {
  StressSummary st;
  if (!f.has_stress) return st;
  st.available = true;
  st.trace_min_GPa = 1e300;
  st.trace_max_GPa = -1e300;
  double sum_zz = 0, sum_tr = 0, max_zz = 0, max_tr = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < f.h.size(); ++k) {
    if (std::isnan(f.h[k]) || std::isnan(f.trace_GPa[k])) continue;
    st.trace_min_GPa = std::min(st.trace_min_GPa, f.trace_GPa[k]);
    st.trace_max_GPa = std::max(st.trace_max_GPa, f.trace_GPa[k]);
    if (w.caps[k] || f.h[k] > w.threshold_A) continue;
    sum_zz += f.szz_GPa[k] * f.szz_GPa[k];
    sum_tr += f.trace_GPa[k] * f.trace_GPa[k];
    max_zz = std::max(max_zz, std::abs(f.szz_GPa[k]));
    max_tr = std::max(max_tr, std::abs(f.trace_GPa[k]));
    ++n;
  }
  st.sigma_zz_over_trace_rms = (n && sum_tr > 0) ? std::sqrt(sum_zz / sum_tr) : kNaN;
  st.sigma_zz_over_trace_max = max_tr > 0 ? max_zz / max_tr : kNaN;
  // The longest ridge.
  double best = -1;
  for (std::size_t r = 0; r < w.ridges.size(); ++r)
    if (w.ridges[r].length_nm > best) {
      best = w.ridges[r].length_nm;
      st.ridge = static_cast<int>(r);
    }
  if (st.ridge >= 0) {
    const Ridge& r = w.ridges[static_cast<std::size_t>(st.ridge)];
    const double a = r.angle_deg * M_PI / 180, ux = std::cos(a), uy = std::sin(a);
    double cx = 0, cy = 0;
    for (const auto& c : r.cells) {
      cx += f.grid.x(c[0]);
      cy += f.grid.y(c[1]);
    }
    cx /= static_cast<double>(r.cells.size());
    cy /= static_cast<double>(r.cells.size());
    double tx = cx, ty = cy;
    if (r.junction[1] < 0 && r.particle[1] < 0 && !r.loop) {
      tx = r.end_A[0];
      ty = r.end_A[1];
    } else if (r.junction[0] < 0 && r.particle[0] < 0 && !r.loop) {
      tx = r.start_A[0];
      ty = r.start_A[1];
    }
    st.along =
        sample_profile(f, span_grid({"stress_along_ridge", cx, cy, ux, uy, 0}, f.grid), step);
    st.across =
        sample_profile(f, span_grid({"stress_across_ridge", tx, ty, -uy, ux, 0}, f.grid), step);
  }
  return st;
}

}  // namespace delam::compare
