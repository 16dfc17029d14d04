#include "delam/scalar/model.hpp"

#include <fmt/format.h>

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_set>

#include "delam/common/error.hpp"

namespace delam::scalar {

Material material_of(const scenario::Scenario& s) {
  const double n = s.sheet.layers;
  Material m;
  m.bending = s.scalar.bending * n * n * n;
  m.tension = s.scalar.tension * n;
  m.adhesion_k = s.scalar.adhesion_k;
  m.contact_kappa = s.scalar.contact_kappa;
  m.z_star = s.scalar.z_star_nm;
  m.pressure = s.scalar.pressure;
  return m;
}

int Grid::site(int i, int j) const {
  if (periodic) {
    i = (i % nx + nx) % nx;
    j = (j % ny + ny) % ny;
  } else if (i < 0 || i >= nx || j < 0 || j >= ny) {
    return -1;
  }
  return j * nx + i;
}

Grid grid_of(const scenario::Scenario& s) {
  const scenario::ScalarLattice lat = scenario::scalar_lattice(s);
  Grid g;
  g.nx = lat.nx;
  g.ny = lat.ny;
  g.a = lat.a / 10.0;
  g.periodic = lat.periodic;
  return g;
}

std::vector<double> substrate_height(const scenario::Scenario& s, const Grid& g) {
  std::vector<double> h(static_cast<std::size_t>(g.count()), 0.0);
  const double lx = g.nx * g.a, ly = g.ny * g.a;
  for (const scenario::Particle& p : s.particles) {
    const double R = p.diameter_nm / 2;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        double dx = g.x(i) - p.center_nm.x, dy = g.y(j) - p.center_nm.y;
        if (g.periodic) {
          dx -= lx * std::round(dx / lx);
          dy -= ly * std::round(dy / ly);
        }
        const double r2 = dx * dx + dy * dy;
        if (r2 >= R * R) continue;
        double& v = h[static_cast<std::size_t>(j * g.nx + i)];
        v = std::max(v, R + std::sqrt(R * R - r2));
      }
  }
  return h;
}

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

void check_grid(const Grid& g) {
  if (g.nx < 3 || g.ny < 3)
    throw Error(fmt::format("scalar lattice {} x {}: needs at least 3 x 3 sites", g.nx, g.ny));
}

/// d = z - s and the site's f(d), eV/nm^3, on the branch `b`.
double force_density(Attachment b, double d, const Material& m) {
  switch (b) {
    case Attachment::contact:
      return m.contact_kappa * d;
    case Attachment::adhered:
      return m.adhesion_k * d;
    case Attachment::free:
      return 0;
  }
  return 0;
}

double stiffness(Attachment b, const Material& m) {
  return b == Attachment::contact ? m.contact_kappa : b == Attachment::adhered ? m.adhesion_k : 0.0;
}

std::uint64_t hash_states(const std::vector<Attachment>& a) {
  std::uint64_t h = 1469598103934665603ull;
  for (Attachment v : a) {
    h ^= static_cast<std::uint64_t>(v) + 1;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

Attachment branch(double d, const Material& m, double tol) {
  if (d <= tol) return Attachment::contact;
  if (d <= m.z_star) return Attachment::adhered;
  return Attachment::free;
}

SpMat elastic_matrix(const Grid& g, double bending, double tension) {
  check_grid(g);
  const int n = g.count();
  std::vector<Triplet> lap, bonds;
  // Rows of L for the interior sites: sum of the four neighbours minus four times the site.
  int row = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const int l = g.site(i - 1, j), r = g.site(i + 1, j), d = g.site(i, j - 1),
                u = g.site(i, j + 1);
      const int here = j * g.nx + i;
      if (r >= 0) {
        bonds.emplace_back(here, here, tension);
        bonds.emplace_back(r, r, tension);
        bonds.emplace_back(here, r, -tension);
        bonds.emplace_back(r, here, -tension);
      }
      if (u >= 0) {
        bonds.emplace_back(here, here, tension);
        bonds.emplace_back(u, u, tension);
        bonds.emplace_back(here, u, -tension);
        bonds.emplace_back(u, here, -tension);
      }
      if (l < 0 || r < 0 || d < 0 || u < 0) continue;
      for (int nb : {l, r, d, u}) lap.emplace_back(row, nb, 1.0);
      lap.emplace_back(row, here, -4.0);
      ++row;
    }
  SpMat L(row, n), D(n, n);
  L.setFromTriplets(lap.begin(), lap.end());
  D.setFromTriplets(bonds.begin(), bonds.end());
  SpMat Lt = L.transpose();
  SpMat K = (bending / (g.a * g.a)) * (Lt * L) + D;
  K.makeCompressed();
  return K;
}

Energies energies(const Grid& g, const Material& m, const std::vector<double>& s,
                  const std::vector<double>& z, double tol) {
  check_grid(g);
  Energies e;
  const double a2 = g.a * g.a;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const int here = j * g.nx + i;
      const int l = g.site(i - 1, j), r = g.site(i + 1, j), d = g.site(i, j - 1),
                u = g.site(i, j + 1);
      const double zi = z[static_cast<std::size_t>(here)];
      if (r >= 0) e.tension += 0.5 * m.tension * std::pow(z[static_cast<std::size_t>(r)] - zi, 2);
      if (u >= 0) e.tension += 0.5 * m.tension * std::pow(z[static_cast<std::size_t>(u)] - zi, 2);
      if (l >= 0 && r >= 0 && d >= 0 && u >= 0) {
        const double lz = z[static_cast<std::size_t>(l)] + z[static_cast<std::size_t>(r)] +
                          z[static_cast<std::size_t>(d)] + z[static_cast<std::size_t>(u)] - 4 * zi;
        e.bending += 0.5 * m.bending / a2 * lz * lz;
      }
      const double dd = zi - s[static_cast<std::size_t>(here)];
      switch (branch(dd, m, tol)) {
        case Attachment::contact:
          e.contact += 0.5 * a2 * m.contact_kappa * dd * dd;
          break;
        case Attachment::adhered:
          e.adhesion += 0.5 * a2 * m.adhesion_k * dd * dd;
          break;
        case Attachment::free:
          e.adhesion += 0.5 * a2 * m.adhesion_k * m.z_star * m.z_star;
          break;
      }
      e.load += a2 * m.pressure * zi;
    }
  return e;
}

Solution solve(const Grid& g, const Material& m, const std::vector<double>& s,
               const SolveOptions& opt, std::vector<Attachment> start) {
  // Every fuse intact: the sheet glued on (adhered, or in contact when z* leaves no adhered
  // branch). Starting on the contact branch instead would let the attached sheet's
  // exponentially small tail (d ~ 1e-9 nm far from a protrusion) creep from contact to adhered
  // a few rows per iteration, across the whole sheet, without changing anything visible.
  if (start.empty())
    start.assign(static_cast<std::size_t>(std::max(g.count(), 0)),
                 m.z_star > opt.contact_tolerance ? Attachment::adhered : Attachment::contact);
  SolveProgress from;
  from.seen = {hash_states(start)};
  from.attachment = std::move(start);
  return solve(g, m, s, opt, std::move(from));
}

Solution solve(const Grid& g, const Material& m, const std::vector<double>& s,
               const SolveOptions& opt, SolveProgress from) {
  check_grid(g);
  const int n = g.count();
  const auto un = static_cast<std::size_t>(n);
  if (s.size() != un) throw Error("scalar::solve: one substrate height per site is required");
  if (from.attachment.size() != un)
    throw Error("scalar::solve: one start branch per site is required");
  const double a2 = g.a * g.a;

  // K' = K + a^2 diag(c): the diagonal is always stored, so the pattern never changes and the
  // symbolic analysis (AMD ordering, elimination tree) is done once.
  SpMat Kp = elastic_matrix(g, m.bending, m.tension);
  {
    SpMat I(n, n);
    I.setIdentity();
    Kp = Kp + I;
    Kp.makeCompressed();
  }
  const SpMat K0 = Kp;  // with the +1 on the diagonal; removed below
  std::vector<double*> diag(un, nullptr);
  std::vector<double> base(un, 0);
  for (int col = 0; col < n; ++col)
    for (SpMat::InnerIterator it(Kp, col); it; ++it)
      if (it.row() == col) {
        diag[static_cast<std::size_t>(col)] = &it.valueRef();
        base[static_cast<std::size_t>(col)] = it.value() - 1.0;
      }

  // CHOLMOD's supernodal Cholesky (through Eigen): K' is symmetric positive definite whenever a
  // site is on a substrate branch; the symbolic analysis (fill-reducing ordering, supernodes) is
  // done once, the numeric factorization once per iteration.
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> cholesky;
  const auto t0 = std::chrono::steady_clock::now();
  cholesky.analyzePattern(Kp);

  Solution sol;
  sol.attachment = std::move(from.attachment);
  sol.iterations = from.iterations;
  sol.factorizations = from.factorizations;
  sol.changes = std::move(from.changes);
  std::vector<std::uint64_t> seen_order = std::move(from.seen);
  if (seen_order.empty()) seen_order.push_back(hash_states(sol.attachment));
  std::unordered_set<std::uint64_t> seen(seen_order.begin(), seen_order.end());
  Eigen::VectorXd b(n), z(n);
  for (std::int64_t it = sol.iterations; it < opt.max_iterations; ++it) {
    bool any_substrate = false;
    for (std::size_t i = 0; i < un; ++i) {
      const double c = stiffness(sol.attachment[i], m);
      any_substrate |= c > 0;
      *diag[i] = base[i] + a2 * c;
      b[static_cast<Eigen::Index>(i)] = a2 * (c * s[i] - m.pressure);
    }
    if (!any_substrate)
      throw Error(
          "scalar model: every site is delaminated, nothing holds the sheet (the linear system "
          "is singular); z* = 0 without a load gives no adhesion at all");
    cholesky.factorize(Kp);
    ++sol.factorizations;
    if (cholesky.info() != Eigen::Success)
      throw Error("scalar model: the sparse Cholesky factorization failed (singular system)");
    z = cholesky.solve(b);
    ++sol.iterations;
    const double bn = b.norm();
    sol.linear_residual = (Kp * z - b).norm() / (bn > 0 ? bn : 1.0);
    if (!std::isfinite(sol.linear_residual) || sol.linear_residual > 1e-6)
      throw Error(fmt::format(
          "scalar model: the linear solve is inaccurate (relative residual {:.3g}): the system "
          "is singular or ill-conditioned",
          sol.linear_residual));
    std::int64_t changed = 0;
    for (std::size_t i = 0; i < un; ++i) {
      const Attachment nb =
          branch(z[static_cast<Eigen::Index>(i)] - s[i], m, opt.contact_tolerance);
      if (nb != sol.attachment[i]) {
        sol.attachment[i] = nb;
        ++changed;
      }
    }
    sol.changes.push_back(changed);
    if (opt.progress) opt.progress(sol.iterations, changed);
    if (changed == 0) {
      sol.converged = true;
      break;
    }
    const std::uint64_t hash = hash_states(sol.attachment);
    if (!seen.insert(hash).second) {
      sol.cycled = true;
      break;
    }
    seen_order.push_back(hash);
    if (opt.on_progress && sol.iterations < opt.max_iterations) {
      SolveProgress now;
      now.attachment = sol.attachment;
      now.iterations = sol.iterations;
      now.factorizations = sol.factorizations;
      now.changes = sol.changes;
      now.seen = seen_order;
      now.solve_seconds =
          from.solve_seconds +
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      opt.on_progress(now);
    }
  }
  if (sol.iterations == from.iterations)  // max_iterations reached before this call
    throw Error(fmt::format("scalar::solve: nothing to continue ({} of at most {} iterations done)",
                            sol.iterations, opt.max_iterations));
  sol.solve_seconds = from.solve_seconds +
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sol.z.assign(z.data(), z.data() + n);

  // Residual of the nonlinear equation with f on the branch each final d falls in.
  Eigen::VectorXd kz = K0 * z - z;  // K0 holds K + I
  double res = 0;
  for (std::size_t i = 0; i < un; ++i) {
    const double d = sol.z[i] - s[i];
    const Attachment br = branch(d, m, opt.contact_tolerance);
    const double r = kz[static_cast<Eigen::Index>(i)] / a2 + force_density(br, d, m) + m.pressure;
    res = std::max(res, std::abs(r));
    switch (br) {
      case Attachment::contact:
        ++sol.contact_sites;
        break;
      case Attachment::adhered:
        ++sol.adhered_sites;
        break;
      case Attachment::free:
        ++sol.free_sites;
        break;
    }
  }
  sol.residual = res;
  sol.energy = energies(g, m, s, sol.z, opt.contact_tolerance);
  return sol;
}

std::optional<std::int64_t> remaining_iterations(const std::vector<std::int64_t>& changes,
                                                 std::int64_t max_remaining) {
  const std::size_t k = changes.size();
  if (k > 0 && changes.back() == 0) return 0;
  if (k < 2 || changes[k - 2] <= 0) return std::nullopt;
  double ratio = static_cast<double>(changes[k - 1]) / static_cast<double>(changes[k - 2]);
  if (k >= 3 && changes[k - 3] > 0)
    ratio = std::sqrt(ratio * static_cast<double>(changes[k - 2]) /
                      static_cast<double>(changes[k - 3]));
  if (!(ratio > 0) || ratio >= 1) return std::nullopt;
  // The j-th solve from now is the one that changes nothing when c_k r^j < 1, i.e. the smallest
  // j > ln c_k / -ln r.
  const double solves =
      std::floor(std::log(static_cast<double>(changes.back())) / -std::log(ratio)) + 1;
  return std::min(max_remaining, static_cast<std::int64_t>(solves));
}

}  // namespace delam::scalar
