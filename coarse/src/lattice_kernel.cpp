#include "delam/coarse/lattice_kernel.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "delam/common/error.hpp"

namespace delam::coarse {

namespace {

constexpr int kBlockRows = 8;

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

/// Harmonic bond p-q (terms/bond_harmonic.hpp): force on p into f (q gets -f); returns the
/// energy.
template <bool Periodic>
[[gnu::always_inline]] inline double bond_term(const Geometry& g, int p, int q,
                                               const BondHarmonic& bond, double* f, int stride) {
  Vec3 del;
  delta<Periodic>(g, p, q, del.x, del.y, del.z);  // x_p - x_q
  const BondForce r = evaluate(bond, del);
  f[0] = r.fscale * del.x;
  f[stride] = r.fscale * del.y;
  f[2 * stride] = r.fscale * del.z;
  return r.energy;
}

/// Improper (I, J, K, L) (terms/improper_harmonic.hpp): the LAMMPS kernel with the vectorizable
/// acos, or the exact kernel (scalar: atan2). Writes fI, fJ, fK, fL (12 components) to
/// out[c * stride]; returns the energy.
template <bool Periodic, bool Exact>
[[gnu::always_inline]] inline double quad_term(const Geometry& g, int qi, int qj, int qk, int ql,
                                               const ImproperHarmonic& imp, double* out,
                                               int stride) {
  Vec3 u, w, t;
  delta<Periodic>(g, qi, qj, u.x, u.y, u.z);
  delta<Periodic>(g, qk, qj, w.x, w.y, w.z);
  delta<Periodic>(g, ql, qk, t.x, t.y, t.z);
  const QuadForce r =
      Exact ? evaluate_exact(imp, u, w, t) : evaluate_lammps<SeriesAcos>(imp, u, w, t);
  const Vec3* f[4] = {&r.fi, &r.fj, &r.fk, &r.fl};
#pragma GCC unroll 4
  for (int a = 0; a < 4; ++a) {
    out[(3 * a) * stride] = f[a]->x;
    out[(3 * a + 1) * stride] = f[a]->y;
    out[(3 * a + 2) * stride] = f[a]->z;
  }
  return r.energy;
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
  BondHarmonic bond;
  ImproperHarmonic improper;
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
void row_direction(const Geometry& geometry, const Row& row_in, const Params& prm, bool with_quad,
                   double* fx, double* fy, double* fz, double* s, double& e_bond, double& e_quad) {
  // Local copies: with the row's offsets and the coordinate pointers in registers the compiler
  // sees every partner index as affine in i and loads rows contiguously instead of gathering.
  const Geometry g = geometry;
  const Row row = row_in;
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
    eb += bond_term<Periodic>(g, row.base + i, bond_partner<D>(row, i), prm.bond, s + i, nx);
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
      eb += bond_term<Periodic>(g, p, q, prm.bond, fb, 1);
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
      eq += quad_term<Periodic, false>(g, quad_index<D, 0>(row, i), row.base + i,
                                       quad_index<D, 2>(row, i), quad_index<D, 3>(row, i),
                                       prm.improper, s + 3 * nx + i, nx);
  } else {
    for (int i = qlo; i < qhi; ++i) {
      int idx[4];
      quad_of<D>(row, i, idx);
      eq += quad_term<Periodic, true>(g, idx[0], idx[1], idx[2], idx[3], prm.improper,
                                      s + 3 * nx + i, nx);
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
              ? quad_term<Periodic, true>(g, idx[0], idx[1], idx[2], idx[3], prm.improper, out, 1)
              : quad_term<Periodic, false>(g, idx[0], idx[1], idx[2], idx[3], prm.improper, out, 1);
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
  const Params prm{model_.bond, model_.improper,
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
  if (model_.adhesion.kind == scenario::AdhesionKind::lj)
    return compute_with(model_.adhesion.lj, x, f);
  return compute_with(model_.adhesion.constant, x, f);
}

template <class AdhesionTerm>
Energies LatticeForces::compute_with(const AdhesionTerm& adhesion, const SoA& x, SoA& f) {
  const std::size_t n = x.size();
  Energies e;
  // One parallel region per evaluation (fewer barriers on busy machines): internal terms colour
  // by colour (each block's energies kept apart and summed in block order), then the external
  // per-particle terms.
  const int nblocks = (lat_.ny + kBlockRows - 1) / kBlockRows;
  block_bond_.assign(static_cast<std::size_t>(nblocks), 0.0);
  block_quad_.assign(static_cast<std::size_t>(nblocks), 0.0);
  const SubstrateWall wall = model_.wall;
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
    // The plane terms (adhesion, substrate wall) of every particle in one SIMD pass.
#pragma omp for simd reduction(+ : e_adh, e_wall, below) schedule(static)
    for (std::int64_t i = 0; i < count; ++i) {
      const double z = x.z[i];
      const PlaneForce a = evaluate(adhesion, z);
      const PlaneForce w = evaluate(wall, z);
      e_adh += a.energy;
      f.z[i] += a.fz + w.fz;
      e_wall += w.energy;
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
        const ParticleForce r =
            evaluate(ind, model_.box.delta({x.x[i], x.y[i], x.z[i]}, ind.center));
        f.x[i] += r.f.x;
        f.y[i] += r.f.y;
        f.z[i] += r.f.z;
        e.indent += r.energy;
      }
    }
  }
  const EdgeSprings& sp = model_.edge;
  for (std::size_t m = 0; m < sp.members.size(); ++m) {
    const int i = sp.members[m];
    const ParticleForce r = evaluate(sp, x.x[i] - sp.anchors[m].x, x.y[i] - sp.anchors[m].y);
    f.x[i] += r.f.x;
    f.y[i] += r.f.y;
    e.edge_springs += r.energy;
  }
  for (const ConstantForce& nu : model_.nuclei)
    for (int i : nu.members) {
      const ParticleForce r = evaluate(nu, {x.x[i], x.y[i], x.z[i]});
      e.nuclei += r.energy;
      f.x[i] += r.f.x;
      f.y[i] += r.f.y;
      f.z[i] += r.f.z;
    }
  return e;
}

}  // namespace delam::coarse
