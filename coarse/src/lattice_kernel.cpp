#include "delam/coarse/lattice_kernel.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "delam/common/error.hpp"

namespace delam::coarse {

void SoA::fill(double v) {
  std::fill(x.begin(), x.end(), v);
  std::fill(y.begin(), y.end(), v);
  std::fill(z.begin(), z.end(), v);
}

SoA to_soa(std::span<const Vec3> v) {
  SoA s;
  s.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    s.x[i] = v[i].x;
    s.y[i] = v[i].y;
    s.z[i] = v[i].z;
  }
  return s;
}

void from_soa(const SoA& s, std::span<Vec3> v) {
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {s.x[i], s.y[i], s.z[i]};
}

namespace {

constexpr double kSmall = 0.001;  // LAMMPS improper_harmonic.cpp SMALL
constexpr int kBlockRows = 8;
constexpr int kAsinTerms = 25;

// Taylor coefficients of asin(y) / y in y^2: c_k = (2k)! / (4^k (k!)^2 (2k + 1)).
struct AsinSeries {
  double c[kAsinTerms];
  AsinSeries() {
    double binomial = 1;  // (2k)! / (4^k (k!)^2)
    for (int k = 0; k < kAsinTerms; ++k) {
      if (k > 0) binomial *= (2.0 * k - 1) / (2.0 * k);
      c[k] = binomial / (2.0 * k + 1);
    }
  }
};
const AsinSeries kAsin;

/// asin(y) for 0 <= y <= 0.5 to ~1e-16 relative (series truncated at 0.25^25 ~ 1e-15 * c_25).
[[gnu::always_inline]] inline double asin_small(double y) {
  const double t = y * y;
  double p = kAsin.c[kAsinTerms - 1];
#pragma GCC unroll 32
  for (int k = kAsinTerms - 2; k >= 0; --k) p = p * t + kAsin.c[k];
  return y * p;
}

/// acos(c) for c in [-1, 1] without a library call, so that loops calling it vectorize:
/// acos(c) = pi - 2 asin(y), y = sqrt((1 + c)/2); for y > 1/2, asin(y) = pi/2 - 2 asin(sqrt((1 -
/// y)/2)).
[[gnu::always_inline]] inline double acos_vectorizable(double c) {
  const double y = std::sqrt(0.5 * (1 + c));
  const bool big = y > 0.5;
  // One series evaluation per lane: on y itself, or on sqrt((1 - y)/2) <= 1/2 for y > 1/2.
  const double z = big ? std::sqrt(0.5 * (1 - y)) : y;
  const double a = asin_small(std::min(z, 0.5));
  return std::numbers::pi - 2 * (big ? 0.5 * std::numbers::pi - 2 * a : a);
}

struct Geometry {
  const double *x, *y, *z;
  bool periodic;
  double lx, ly, inv_lx, inv_ly;
};

/// b - a, minimum image in x and y when Periodic (a compile-time choice: no branch in SIMD loops).
template <bool Periodic>
[[gnu::always_inline]] inline void delta(const Geometry& g, int b, int a, double& dx, double& dy,
                                         double& dz) {
  dx = g.x[b] - g.x[a];
  dy = g.y[b] - g.y[a];
  dz = g.z[b] - g.z[a];
  if constexpr (Periodic) {
    dx -= g.lx * std::nearbyint(dx * g.inv_lx);
    dy -= g.ly * std::nearbyint(dy * g.inv_ly);
  }
}

/// Harmonic bond p-q (E = k (r - r0)^2): force on p into f (q gets -f); returns the energy.
template <bool Periodic>
[[gnu::always_inline]] inline double bond_term(const Geometry& g, int p, int q, double k, double r0,
                                               double* f, int stride) {
  double dx, dy, dz;
  delta<Periodic>(g, p, q, dx, dy, dz);  // x_p - x_q
  const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double dr = r - r0;
  const double fbond = -2.0 * k * dr / r;
  f[0] = fbond * dx;
  f[stride] = fbond * dy;
  f[2 * stride] = fbond * dz;
  return k * dr * dr;
}

/// LAMMPS improper harmonic on (I, J, K, L) with chi0 = pi, the same algebra as the reference
/// kernel (terms/improper_harmonic.cpp) with a vectorizable acos. Writes fI, fJ, fK, fL (12
/// components) to out[c * stride]; returns the energy.
template <bool Periodic>
[[gnu::always_inline]] inline double quad_term(const Geometry& g, int qi, int qj, int qk, int ql,
                                               double k, double chi0, double* out, int stride) {
  double ux, uy, uz, wx, wy, wz, tx, ty, tz;
  delta<Periodic>(g, qi, qj, ux, uy, uz);
  delta<Periodic>(g, qk, qj, wx, wy, wz);
  delta<Periodic>(g, ql, qk, tx, ty, tz);
  const double uu = ux * ux + uy * uy + uz * uz, ww = wx * wx + wy * wy + wz * wz,
               tt = tx * tx + ty * ty + tz * tz;
  const double ru = 1 / std::sqrt(uu), rw = 1 / std::sqrt(ww), rt = 1 / std::sqrt(tt);
  const double c0 = (ux * tx + uy * ty + uz * tz) * ru * rt;
  const double c1 = (ux * wx + uy * wy + uz * wz) * ru * rw;
  const double c2 = -(tx * wx + ty * wy + tz * wz) * rt * rw;
  const double q1 = std::max(1 - c1 * c1, kSmall), q2 = std::max(1 - c2 * c2, kSmall);
  const double s12 = 1 / std::sqrt(q1 * q2);
  const double c = std::clamp((c1 * c2 + c0) * s12, -1.0, 1.0);
  const double s = std::max(std::sqrt(1 - c * c), kSmall);
  const double domega = acos_vectorizable(c) - chi0;
  const double gc = -2 * k * domega / s;  // dE/dc
  const double a0 = s12, a1 = s12 * c2 + c * c1 / q1, a2 = s12 * c1 + c * c2 / q2;
  const double urt = ru * rt, urw = ru * rw, trw = rt * rw;
  const double c0u = c0 / uu, c0t = c0 / tt, c1u = c1 / uu, c1w = c1 / ww, c2t = c2 / tt,
               c2w = c2 / ww;
  // gu = a0 dc0/du + a1 dc1/du; gw = a1 dc1/dw + a2 dc2/dw; gt = a0 dc0/dt + a2 dc2/dt
  const double gux = a0 * (urt * tx - c0u * ux) + a1 * (urw * wx - c1u * ux);
  const double guy = a0 * (urt * ty - c0u * uy) + a1 * (urw * wy - c1u * uy);
  const double guz = a0 * (urt * tz - c0u * uz) + a1 * (urw * wz - c1u * uz);
  const double gwx = a1 * (urw * ux - c1w * wx) + a2 * (-trw * tx - c2w * wx);
  const double gwy = a1 * (urw * uy - c1w * wy) + a2 * (-trw * ty - c2w * wy);
  const double gwz = a1 * (urw * uz - c1w * wz) + a2 * (-trw * tz - c2w * wz);
  const double gtx = a0 * (urt * ux - c0t * tx) + a2 * (-trw * wx - c2t * tx);
  const double gty = a0 * (urt * uy - c0t * ty) + a2 * (-trw * wy - c2t * ty);
  const double gtz = a0 * (urt * uz - c0t * tz) + a2 * (-trw * wz - c2t * tz);
  out[0] = -gc * gux, out[stride] = -gc * guy, out[2 * stride] = -gc * guz;  // I
  out[3 * stride] = gc * (gux + gwx), out[4 * stride] = gc * (guy + gwy),
          out[5 * stride] = gc * (guz + gwz);  // J
  out[6 * stride] = -gc * (gwx - gtx), out[7 * stride] = -gc * (gwy - gty),
          out[8 * stride] = -gc * (gwz - gtz);                                              // K
  out[9 * stride] = -gc * gtx, out[10 * stride] = -gc * gty, out[11 * stride] = -gc * gtz;  // L
  return k * domega * domega;
}

/// Exact-kernel quad (signed dihedral, Blondel-Karplus gradient); scalar (atan2).
template <bool Periodic>
inline double quad_term_exact(const Geometry& g, int qi, int qj, int qk, int ql, double k,
                              double chi0, double out[12]) {
  Vec3 u, w, t;
  delta<Periodic>(g, qi, qj, u.x, u.y, u.z);
  delta<Periodic>(g, qk, qj, w.x, w.y, w.z);
  delta<Periodic>(g, ql, qk, t.x, t.y, t.z);
  const Vec3 b1 = -u, m = cross(b1, w), n = cross(w, t);
  const double b2n = norm(w);
  const double phi = std::atan2(b2n * dot(b1, n), dot(m, n));
  const double dchi = std::abs(phi) - chi0;
  const double de = 2 * k * dchi * (phi < 0 ? -1.0 : 1.0);
  const Vec3 di = (-b2n / dot(m, m)) * m, dl = (b2n / dot(n, n)) * n;
  const double p1 = dot(b1, w) / (b2n * b2n), p3 = dot(t, w) / (b2n * b2n);
  const Vec3 dj = -(1 + p1) * di + p3 * dl, dk = p1 * di - (1 + p3) * dl;
  const Vec3 f[4] = {-de * di, -de * dj, -de * dk, -de * dl};
  for (int a = 0; a < 4; ++a) {
    out[3 * a] = f[a].x;
    out[3 * a + 1] = f[a].y;
    out[3 * a + 2] = f[a].z;
  }
  return k * dchi * dchi;
}

/// Index offsets of one lattice row: E +1, W -1, UR/UL in the row above, DR in the row below
/// (odd rows are shifted right by a/2). Columns outside [0, nx) wrap when periodic.
struct Row {
  int nx, j, base, up, down, par;
  bool periodic;
  /// Column c, wrapped when Wrap (only the seam columns of periodic sheets need it).
  template <bool Wrap>
  int col(int c) const {
    if constexpr (Wrap) return (c + nx) % nx;
    return c;
  }
  template <bool Wrap = false>
  int e(int i) const {
    return base + col<Wrap>(i + 1);
  }
  template <bool Wrap = false>
  int w(int i) const {
    return base + col<Wrap>(i - 1);
  }
  template <bool Wrap = false>
  int ur(int i) const {
    return up + col<Wrap>(i + par);
  }
  template <bool Wrap = false>
  int ul(int i) const {
    return up + col<Wrap>(i + par - 1);
  }
  template <bool Wrap = false>
  int dr(int i) const {
    return down + col<Wrap>(i + par);
  }
};

enum Dir { kE, kNE, kNW };

}  // namespace

LatticeForces::LatticeForces(const scenario::SheetLattice& lattice, const Model& model, int threads)
    : lat_(lattice), model_(model), threads_(std::max(1, threads)) {
  const int nblocks = (lat_.ny + kBlockRows - 1) / kBlockRows;
  colours_.assign(3, {});
  for (int b = 0; b < nblocks; ++b) {
    int colour = b % 2;
    // Periodic with an odd number of blocks: the last and the first block touch (rows ny-1, 0).
    if (lat_.periodic && nblocks % 2 == 1 && b == nblocks - 1 && nblocks > 1) colour = 2;
    colours_[static_cast<std::size_t>(colour)].push_back(
        {b * kBlockRows, std::min(lat_.ny, (b + 1) * kBlockRows)});
  }
  candidates_.assign(model_.indenters.size(), {});
  scratch_.assign(static_cast<std::size_t>(threads_), {});
}

namespace {

struct Params {
  double kb, r0, kq, chi0;
  bool exact;
};

/// Bond partner and quad (I, J, K, L) of direction D for column i of a row.
template <int D, bool Wrap = false>
inline int bond_partner(const Row& row, int i) {
  if constexpr (D == kE) return row.e<Wrap>(i);
  if constexpr (D == kNE) return row.ur<Wrap>(i);
  return row.ul<Wrap>(i);
}
/// Member A (0 = I, 2 = K, 3 = L) of the quad of direction D at column i (no wrapping).
template <int D, int A>
inline int quad_index(const Row& row, int i) {
  if constexpr (D == kE) return A == 0 ? row.ur(i) : A == 2 ? row.e(i) : row.dr(i);
  if constexpr (D == kNE) return A == 0 ? row.e(i) : A == 2 ? row.ur(i) : row.ul(i);
  return A == 0 ? row.ur(i) : A == 2 ? row.ul(i) : row.w(i);
}
template <int D, bool Wrap = false>
inline void quad_of(const Row& row, int i, int idx[4]) {
  idx[1] = row.base + i;
  if constexpr (D == kE) {
    idx[0] = row.ur<Wrap>(i), idx[2] = row.e<Wrap>(i), idx[3] = row.dr<Wrap>(i);
  } else if constexpr (D == kNE) {
    idx[0] = row.e<Wrap>(i), idx[2] = row.ur<Wrap>(i), idx[3] = row.ul<Wrap>(i);
  } else {
    idx[0] = row.ur<Wrap>(i), idx[2] = row.ul<Wrap>(i), idx[3] = row.w<Wrap>(i);
  }
}

/// Bonds and quads of one direction in one row. Interior columns (partners at constant
/// offsets) are computed by a SIMD loop into scratch s (15 x nx) and then added to f; the two
/// seam columns of periodic sheets are done one by one.
template <int D, bool Periodic>
void row_direction(const Geometry& g, const Row& row, const Params& prm, bool with_quad, double* fx,
                   double* fy, double* fz, double* s, double& e_bond, double& e_quad) {
  const int nx = row.nx;
  constexpr bool periodic = Periodic;
  int lo = 0, hi = nx;  // bond columns [lo, hi)
  if (!periodic) {
    if constexpr (D == kE) hi = nx - 1;
    if constexpr (D == kNE) hi = nx - row.par;
    if constexpr (D == kNW) lo = 1 - row.par;
  }
  const int vlo = periodic ? 1 : lo, vhi = periodic ? nx - 1 : hi;
  double eb = 0;
#pragma omp simd reduction(+ : eb)
  for (int i = vlo; i < vhi; ++i)
    eb += bond_term<Periodic>(g, row.base + i, bond_partner<D>(row, i), prm.kb, prm.r0, s + i, nx);
#pragma omp simd
  for (int i = vlo; i < vhi; ++i) {
    const int p = row.base + i;
    fx[p] += s[i];
    fy[p] += s[nx + i];
    fz[p] += s[2 * nx + i];
  }
#pragma omp simd
  for (int i = vlo; i < vhi; ++i) {
    const int q = bond_partner<D>(row, i);
    fx[q] -= s[i];
    fy[q] -= s[nx + i];
    fz[q] -= s[2 * nx + i];
  }
  if (periodic)
    for (int i : {0, nx - 1}) {
      double fb[3];
      const int p = row.base + i, q = bond_partner<D, true>(row, i);
      eb += bond_term<Periodic>(g, p, q, prm.kb, prm.r0, fb, 1);
      fx[p] += fb[0], fy[p] += fb[1], fz[p] += fb[2];
      fx[q] -= fb[0], fy[q] -= fb[1], fz[q] -= fb[2];
    }
  e_bond += eb;
  if (!with_quad) return;

  lo = 0, hi = nx;  // quad columns
  if (!periodic) {
    if constexpr (D == kE) hi = nx - 1;
    if constexpr (D == kNE) lo = 1 - row.par, hi = nx - 1;
    if constexpr (D == kNW) lo = 1, hi = nx - row.par;
  }
  const int qlo = periodic ? 1 : lo, qhi = periodic ? nx - 1 : hi;
  double eq = 0;
  if (!prm.exact) {
#pragma omp simd reduction(+ : eq)
    for (int i = qlo; i < qhi; ++i)
      eq += quad_term<Periodic>(g, quad_index<D, 0>(row, i), row.base + i, quad_index<D, 2>(row, i),
                                quad_index<D, 3>(row, i), prm.kq, prm.chi0, s + 3 * nx + i, nx);
  } else {
    for (int i = qlo; i < qhi; ++i) {
      int idx[4];
      quad_of<D>(row, i, idx);
      double out[12];
      eq += quad_term_exact<Periodic>(g, idx[0], idx[1], idx[2], idx[3], prm.kq, prm.chi0, out);
      for (int c = 0; c < 12; ++c) s[(3 + c) * nx + i] = out[c];
    }
  }
  // Within one pass every column writes a different particle, so the adds vectorize.
  auto scatter = [&](auto member, int a) {
#pragma omp simd
    for (int i = qlo; i < qhi; ++i) {
      const int t = member(i);
      fx[t] += s[(3 + 3 * a) * nx + i];
      fy[t] += s[(4 + 3 * a) * nx + i];
      fz[t] += s[(5 + 3 * a) * nx + i];
    }
  };
  scatter([&](int i) { return quad_index<D, 0>(row, i); }, 0);
  scatter([&](int i) { return row.base + i; }, 1);
  scatter([&](int i) { return quad_index<D, 2>(row, i); }, 2);
  scatter([&](int i) { return quad_index<D, 3>(row, i); }, 3);
  if (periodic)
    for (int i : {0, nx - 1}) {
      int idx[4];
      quad_of<D, true>(row, i, idx);
      double out[12];
      eq +=
          prm.exact
              ? quad_term_exact<Periodic>(g, idx[0], idx[1], idx[2], idx[3], prm.kq, prm.chi0, out)
              : quad_term<Periodic>(g, idx[0], idx[1], idx[2], idx[3], prm.kq, prm.chi0, out, 1);
      for (int a = 0; a < 4; ++a) {
        fx[idx[a]] += out[3 * a];
        fy[idx[a]] += out[3 * a + 1];
        fz[idx[a]] += out[3 * a + 2];
      }
    }
  e_quad += eq;
}

}  // namespace

void LatticeForces::rows_internal(const SoA& xs, SoA& f, int row_begin, int row_end, double& e_bond,
                                  double& e_quad, std::vector<double>& scratch) const {
  const int nx = lat_.nx, ny = lat_.ny;
  const bool periodic = lat_.periodic;
  const Geometry g{xs.x.data(),   xs.y.data(),   xs.z.data(),       periodic,
                   lat_.size_x(), lat_.size_y(), 1 / lat_.size_x(), 1 / lat_.size_y()};
  const Params prm{model_.bond.k, model_.bond.r0, model_.improper.k, model_.improper.chi0,
                   model_.improper.kernel == scenario::BendingKernel::exact};
  scratch.resize(static_cast<std::size_t>(15) * nx);
  double* s = scratch.data();
  for (int j = row_begin; j < row_end; ++j) {
    const bool has_up = periodic || j + 1 < ny, has_down = periodic || j >= 1;
    const Row row{nx, j, j * nx, ((j + 1) % ny) * nx, ((j - 1 + ny) % ny) * nx, j & 1, periodic};
    double *fx = f.x.data(), *fy = f.y.data(), *fz = f.z.data();
    if (periodic) {
      row_direction<kE, true>(g, row, prm, true, fx, fy, fz, s, e_bond, e_quad);
      row_direction<kNE, true>(g, row, prm, true, fx, fy, fz, s, e_bond, e_quad);
      row_direction<kNW, true>(g, row, prm, true, fx, fy, fz, s, e_bond, e_quad);
      continue;
    }
    row_direction<kE, false>(g, row, prm, has_up && has_down, fx, fy, fz, s, e_bond, e_quad);
    if (!has_up) continue;
    row_direction<kNE, false>(g, row, prm, true, fx, fy, fz, s, e_bond, e_quad);
    row_direction<kNW, false>(g, row, prm, true, fx, fy, fz, s, e_bond, e_quad);
  }
}

void LatticeForces::update_indenter_candidates(const SoA& x) {
  const std::size_t n = x.size();
  bool rebuild = cand_x_.size() != n;
  if (!rebuild) {
    const double limit = 0.25 * skin_ * skin_;  // moved more than skin/2 in-plane
    for (std::size_t i = 0; i < n && !rebuild; ++i) {
      const double dx = x.x[i] - cand_x_[i], dy = x.y[i] - cand_y_[i];
      rebuild = dx * dx + dy * dy > limit;
    }
  }
  if (!rebuild) return;
  cand_x_ = x.x;
  cand_y_ = x.y;
  const SimBox& box = model_.box;
  for (std::size_t s = 0; s < model_.indenters.size(); ++s) {
    const auto& ind = model_.indenters[s];
    const double reach = ind.radius + skin_;
    auto& list = candidates_[s];
    list.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 d = box.delta({x.x[i], x.y[i], 0}, {ind.center.x, ind.center.y, 0});
      if (d.x * d.x + d.y * d.y < reach * reach) list.push_back(static_cast<int>(i));
    }
  }
}

Energies LatticeForces::compute(const SoA& x, SoA& f) {
  const std::size_t n = x.size();
  Energies e;
  // One parallel region per evaluation (fewer barriers on busy machines): internal terms colour
  // by colour (each block's energies kept apart and summed in block order), then the external
  // per-particle terms.
  const int nblocks = (lat_.ny + kBlockRows - 1) / kBlockRows;
  block_bond_.assign(static_cast<std::size_t>(nblocks), 0.0);
  block_quad_.assign(static_cast<std::size_t>(nblocks), 0.0);
  const double fad = model_.adhesion.force.z, rc = model_.wall.cutoff, eps = model_.wall.epsilon;
  double e_adh = 0, e_wall = 0;
  long below = 0;
  const auto count = static_cast<std::int64_t>(n);
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < count; ++i) f.x[i] = f.y[i] = f.z[i] = 0;
    std::vector<double>& scratch = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
    for (const auto& blocks : colours_) {
      const int nb = static_cast<int>(blocks.size());
#pragma omp for schedule(static)
      for (int b = 0; b < nb; ++b) {
        const Block& blk = blocks[static_cast<std::size_t>(b)];
        const std::size_t id = static_cast<std::size_t>(blk.row_begin / kBlockRows);
        rows_internal(x, f, blk.row_begin, blk.row_end, block_bond_[id], block_quad_[id], scratch);
      }
    }
#pragma omp for simd reduction(+ : e_adh, e_wall, below) schedule(static)
    for (std::int64_t i = 0; i < count; ++i) {
      const double z = x.z[i];
      e_adh -= fad * z;
      const double dr = std::max(rc - z, 0.0);
      f.z[i] += fad + 2 * eps * dr;
      e_wall += eps * dr * dr;
      below += z > 0 ? 0 : 1;
    }
  }
  for (int b = 0; b < nblocks; ++b) {
    e.bond += block_bond_[static_cast<std::size_t>(b)];
    e.improper += block_quad_[static_cast<std::size_t>(b)];
  }
  if (below > 0) {
    for (std::size_t i = 0; i < n; ++i)
      if (!(x.z[i] > 0))
        throw Error(fmt::format("particle {} is at or below the substrate plane (z = {:.6g} A)",
                                i + 1, x.z[i]));
  }
  e.adhesion = e_adh;
  e.wall = e_wall;

  if (!model_.indenters.empty()) {
    update_indenter_candidates(x);
    for (std::size_t s = 0; s < model_.indenters.size(); ++s) {
      const auto& ind = model_.indenters[s];
      for (int i : candidates_[s]) {
        const Vec3 d = model_.box.delta({x.x[i], x.y[i], x.z[i]}, ind.center);
        const double r2 = dot(d, d);
        if (r2 >= ind.radius * ind.radius) continue;
        const double r = std::sqrt(r2), dr = r - ind.radius, fmag = ind.k * dr * dr / r;
        f.x[i] += fmag * d.x;
        f.y[i] += fmag * d.y;
        f.z[i] += fmag * d.z;
        e.indent -= ind.k / 3 * dr * dr * dr;
      }
    }
  }
  const EdgeSprings& sp = model_.edge;
  for (std::size_t m = 0; m < sp.members.size(); ++m) {
    const int i = sp.members[m];
    const double dx = x.x[i] - sp.anchors[m].x, dy = x.y[i] - sp.anchors[m].y;
    f.x[i] -= sp.k * dx;
    f.y[i] -= sp.k * dy;
    e.edge_springs += 0.5 * sp.k * (dx * dx + dy * dy);
  }
  for (const ConstantForce& nu : model_.nuclei)
    for (int i : nu.members) {
      e.nuclei -= nu.force.x * x.x[i] + nu.force.y * x.y[i] + nu.force.z * x.z[i];
      f.x[i] += nu.force.x;
      f.y[i] += nu.force.y;
      f.z[i] += nu.force.z;
    }
  return e;
}

}  // namespace delam::coarse
