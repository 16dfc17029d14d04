#include "delam/coarse/minimize.hpp"

#include <fmt/format.h>

#include <cmath>
#include <deque>
#include <vector>

#include "delam/coarse/lattice_kernel.hpp"
#include "delam/common/error.hpp"
#include "delam/common/progress.hpp"
#include "delam/common/units.hpp"

namespace delam::coarse {

FireResult minimize_fire(System& sys, const FireOptions& o) {
  const std::size_t n = sys.state.x.size();
  std::unique_ptr<LatticeForces> fast;
  if (sys.lattice) fast = std::make_unique<LatticeForces>(*sys.lattice, sys.model, o.threads);
  SoA x = to_soa(sys.state.x), v, f;
  v.resize(n);
  v.fill(0.0);
  f.resize(n);
  std::vector<Vec3> fa(n);
  auto forces = [&]() -> Energies {
    if (fast) return fast->compute(x, f);
    from_soa(x, sys.state.x);
    EvalOptions opt;
    opt.damping = false;
    const Energies e = evaluate_reference(sys, fa, opt).energy;
    f = to_soa(fa);
    return e;
  };
  auto max_force = [&] {
    double m = 0;
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, f.x[i] * f.x[i] + f.y[i] * f.y[i] + f.z[i] * f.z[i]);
    return std::sqrt(m);
  };

  const double dt0 = o.dt_start > 0 ? o.dt_start : sys.model.timestep;
  const double dtmax = o.dt_max_factor * dt0, dtmin = o.dt_min_factor * dt0;
  const double inv_m = metal::ftm2v / sys.model.mass;  // (eV/A) / (g/mol) -> A/ps^2
  double dt = dt0, alpha = o.alpha_start;
  int positive = 0, negative = 0;
  std::int64_t it = 0;
  if (o.resume) {
    it = o.resume->iteration;
    dt = o.resume->dt;
    alpha = o.resume->alpha;
    positive = o.resume->positive;
    negative = o.resume->negative;
    x = to_soa(o.resume->x);
    v = to_soa(o.resume->v);
  }
  Progress progress("coarse fire", 0, 2.0, o.quiet);

  FireResult r;
  Energies e;
  try {
    e = forces();
  } catch (const Error& err) {
    throw Error(fmt::format("fire iteration 0: {}", err.what()));
  }
  r.max_force = max_force();
  for (; it < o.max_iterations && r.max_force >= o.force_tolerance; ++it) {
    if (o.on_checkpoint && o.checkpoint_every > 0 && it > 0 && it % o.checkpoint_every == 0) {
      FireState st{it, dt, alpha, positive, negative, std::vector<Vec3>(n), std::vector<Vec3>(n)};
      from_soa(x, st.x);
      from_soa(v, st.v);
      o.on_checkpoint(st);
    }
    double power = 0, vv = 0, ff = 0;
    for (std::size_t i = 0; i < n; ++i) {
      power += f.x[i] * v.x[i] + f.y[i] * v.y[i] + f.z[i] * v.z[i];
      vv += v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
      ff += f.x[i] * f.x[i] + f.y[i] * f.y[i] + f.z[i] * f.z[i];
    }
    if (power > 0) {
      ++positive;
      negative = 0;
      if (positive > o.delay_steps) {
        dt = std::min(dt * o.dt_grow, dtmax);
        alpha *= o.alpha_shrink;
      }
    } else {
      positive = 0;
      if (++negative > o.max_uphill) break;
      if (it >= o.delay_steps) {
        dt = std::max(dt * o.dt_shrink, dtmin);
        alpha = o.alpha_start;
      }
      // Half a step back, and stop (FIRE 2.0 "halfstepback").
      for (std::size_t i = 0; i < n; ++i) {
        x.x[i] -= 0.5 * dt * v.x[i];
        x.y[i] -= 0.5 * dt * v.y[i];
        x.z[i] -= 0.5 * dt * v.z[i];
      }
      v.fill(0.0);
      vv = 0;
    }
    // Semi-implicit Euler, then mixing with the new velocity (FIRE 2.0 order).
    for (std::size_t i = 0; i < n; ++i) {
      v.x[i] += dt * inv_m * f.x[i];
      v.y[i] += dt * inv_m * f.y[i];
      v.z[i] += dt * inv_m * f.z[i];
    }
    vv = 0;
    for (std::size_t i = 0; i < n; ++i) vv += v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
    const double scale = ff > 0 ? alpha * std::sqrt(vv / ff) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      v.x[i] = (1 - alpha) * v.x[i] + scale * f.x[i];
      v.y[i] = (1 - alpha) * v.y[i] + scale * f.y[i];
      v.z[i] = (1 - alpha) * v.z[i] + scale * f.z[i];
      x.x[i] += dt * v.x[i];
      x.y[i] += dt * v.y[i];
      x.z[i] += dt * v.z[i];
    }
    try {
      e = forces();
    } catch (const Error& err) {
      throw Error(fmt::format("fire iteration {}: {}", it + 1, err.what()));
    }
    r.max_force = max_force();
    if (!std::isfinite(r.max_force)) throw Error(fmt::format("fire iteration {}: non-finite forces", it + 1));
    progress.update(it + 1, r.max_force, "max |F| (eV/A)");
  }
  r.iterations = it;
  r.converged = r.max_force < o.force_tolerance;
  r.energy = e;
  r.wall_seconds = progress.elapsed_s();
  from_soa(x, sys.state.x);
  for (Vec3& vi : sys.state.v) vi = {};
  from_soa(f, sys.state.f);
  return r;
}

}  // namespace delam::coarse

namespace delam::coarse {
namespace {

double dot_all(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

LbfgsResult relax_lbfgs(System& sys, const LbfgsOptions& o) {
  const std::size_t n = sys.state.x.size(), dim = 3 * n;
  std::unique_ptr<LatticeForces> fast;
  if (sys.lattice) fast = std::make_unique<LatticeForces>(*sys.lattice, sys.model, o.threads);
  SoA xs = to_soa(sys.state.x), fs;
  fs.resize(n);
  std::vector<Vec3> fa(n);
  LbfgsResult r;
  // g = -F (the "gradient" of the force field), packed (x0 y0 z0 x1 ...).
  auto gradient = [&](const std::vector<double>& x, std::vector<double>& g) {
    for (std::size_t i = 0; i < n; ++i) xs.x[i] = x[3 * i], xs.y[i] = x[3 * i + 1], xs.z[i] = x[3 * i + 2];
    if (fast) {
      r.energy = fast->compute(xs, fs);
    } else {
      from_soa(xs, sys.state.x);
      EvalOptions opt;
      opt.damping = false;
      r.energy = evaluate_reference(sys, fa, opt).energy;
      fs = to_soa(fa);
    }
    for (std::size_t i = 0; i < n; ++i) g[3 * i] = -fs.x[i], g[3 * i + 1] = -fs.y[i], g[3 * i + 2] = -fs.z[i];
    ++r.force_evaluations;
  };
  auto max_force = [&](const std::vector<double>& g) {
    double m = 0;
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, g[3 * i] * g[3 * i] + g[3 * i + 1] * g[3 * i + 1] + g[3 * i + 2] * g[3 * i + 2]);
    return std::sqrt(m);
  };
  auto max_particle_norm = [&](const std::vector<double>& p) {
    double m = 0;
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, p[3 * i] * p[3 * i] + p[3 * i + 1] * p[3 * i + 1] + p[3 * i + 2] * p[3 * i + 2]);
    return std::sqrt(m);
  };

  std::vector<double> x(dim), g(dim), xn(dim), gn(dim), p(dim), q(dim);
  for (std::size_t i = 0; i < n; ++i) x[3 * i] = xs.x[i], x[3 * i + 1] = xs.y[i], x[3 * i + 2] = xs.z[i];
  gradient(x, g);
  std::deque<std::vector<double>> S, Y;
  std::deque<double> rho;
  Progress progress("coarse relax (L-BFGS)", 0, 2.0, o.quiet);
  r.max_force = max_force(g);
  std::int64_t it = 0;
  for (; it < o.max_iterations && r.max_force >= o.force_tolerance; ++it) {
    // Two-loop recursion: p = -H g.
    q = g;
    std::vector<double> alpha(S.size());
    for (std::size_t k = S.size(); k-- > 0;) {
      alpha[k] = rho[k] * dot_all(S[k], q);
      for (std::size_t i = 0; i < dim; ++i) q[i] -= alpha[k] * Y[k][i];
    }
    const double gamma = S.empty() ? 1e-3 : dot_all(S.back(), Y.back()) / dot_all(Y.back(), Y.back());
    for (double& v : q) v *= gamma;
    for (std::size_t k = 0; k < S.size(); ++k) {
      const double beta = rho[k] * dot_all(Y[k], q);
      for (std::size_t i = 0; i < dim; ++i) q[i] += S[k][i] * (alpha[k] - beta);
    }
    for (std::size_t i = 0; i < dim; ++i) p[i] = -q[i];
    double slope = dot_all(g, p);
    if (!(slope < 0)) {  // not a descent direction: restart along the force
      S.clear(), Y.clear(), rho.clear();
      for (std::size_t i = 0; i < dim; ++i) p[i] = -1e-3 * g[i];
      slope = dot_all(g, p);
    }
    // Force-zero line search: secant steps on phi'(a) = g(x + a p) . p, from a capped first step.
    const double pmax = max_particle_norm(p);
    double a_lo = 0, d_lo = slope, a = pmax > o.max_move ? o.max_move / pmax : 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 20; ++ls) {
      for (std::size_t i = 0; i < dim; ++i) xn[i] = x[i] + a * p[i];
      try {
        gradient(xn, gn);
      } catch (const Error&) {  // through the substrate: shorter
        a = 0.5 * (a_lo + a);
        continue;
      }
      const double d = dot_all(gn, p);
      accepted = true;
      if (std::abs(d) <= 0.5 * std::abs(slope)) break;  // the directional force dropped enough
      double next = d != d_lo ? a - d * (a - a_lo) / (d - d_lo) : 2 * a;
      if (d < 0) {  // still going downhill: extrapolate, at most 4x
        if (!(next > a) || next > 4 * a) next = 2 * a;
        a_lo = a, d_lo = d;
      } else if (!(next > a_lo && next < a)) {
        next = 0.5 * (a_lo + a);
      }
      if (max_particle_norm(p) * next > 4 * o.max_move) break;
      a = next;
    }
    if (!accepted) throw Error(fmt::format("relaxation iteration {}: every trial step goes through the substrate", it + 1));
    std::vector<double> s_new(dim), y_new(dim);
    for (std::size_t i = 0; i < dim; ++i) s_new[i] = xn[i] - x[i], y_new[i] = gn[i] - g[i];
    const double sy = dot_all(s_new, y_new);
    if (sy > 1e-14 * std::sqrt(dot_all(s_new, s_new) * dot_all(y_new, y_new))) {
      S.push_back(std::move(s_new));
      Y.push_back(std::move(y_new));
      rho.push_back(1 / sy);
      if (static_cast<int>(S.size()) > o.memory) S.pop_front(), Y.pop_front(), rho.pop_front();
    }
    x.swap(xn);
    g.swap(gn);
    r.max_force = max_force(g);
    if (!std::isfinite(r.max_force)) throw Error(fmt::format("relaxation iteration {}: non-finite forces", it + 1));
    progress.update(it + 1, r.max_force, "max |F| (eV/A)");
  }
  r.iterations = it;
  r.converged = r.max_force < o.force_tolerance;
  for (std::size_t i = 0; i < n; ++i) sys.state.x[i] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  for (Vec3& v : sys.state.v) v = {};
  return r;
}

}  // namespace delam::coarse

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>

namespace delam::coarse {

NewtonResult relax_newton(System& sys, const NewtonOptions& o) {
  const std::size_t n = sys.state.x.size();
  const auto dim = static_cast<Eigen::Index>(3 * n);
  std::unique_ptr<LatticeForces> fast;
  if (sys.lattice) fast = std::make_unique<LatticeForces>(*sys.lattice, sys.model, o.threads);
  NewtonResult r;
  SoA xs = to_soa(sys.state.x), fs;
  fs.resize(n);
  std::vector<Vec3> fa(n);
  auto forces = [&](const SoA& x, SoA& f) {
    ++r.force_evaluations;
    if (fast) return fast->compute(x, f);
    from_soa(x, sys.state.x);
    EvalOptions opt;
    opt.damping = false;
    const Energies e = evaluate_reference(sys, fa, opt).energy;
    f = to_soa(fa);
    return e;
  };
  auto norms = [&](const SoA& f, double& maxf) {
    double sum = 0, m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double q = f.x[i] * f.x[i] + f.y[i] * f.y[i] + f.z[i] * f.z[i];
      sum += q;
      m = std::max(m, q);
    }
    maxf = std::sqrt(m);
    return std::sqrt(sum);
  };

  // Which particles each particle's force depends on (itself and every term partner).
  std::vector<std::vector<int>> deps(n);
  for (std::size_t i = 0; i < n; ++i) deps[i].push_back(static_cast<int>(i));
  auto link = [&](std::initializer_list<int> members) {
    for (int a : members)
      for (int b : members)
        if (a != b) deps[static_cast<std::size_t>(a)].push_back(b);
  };
  for (const Bond& b : sys.topology.bonds) link({b.i, b.j});
  for (const Quad& q : sys.topology.quads) link({q.i, q.j, q.k, q.l});
  for (auto& d : deps) {
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
  }
  // Greedy colouring: perturbed particles in one colour touch disjoint sets of forces.
  std::vector<int> colour(n, -1), owner_mark(n, -1);
  std::vector<std::vector<int>> members;
  {
    std::vector<int> stamp(n, -1);
    for (std::size_t p = 0; p < n; ++p) {
      std::vector<char> used;
      for (int i : deps[p])
        for (int q : deps[static_cast<std::size_t>(i)]) {
          const int c = colour[static_cast<std::size_t>(q)];
          if (c >= 0) {
            if (static_cast<std::size_t>(c) >= used.size()) used.resize(static_cast<std::size_t>(c) + 1, 0);
            used[static_cast<std::size_t>(c)] = 1;
          }
        }
      int c = 0;
      while (static_cast<std::size_t>(c) < used.size() && used[static_cast<std::size_t>(c)]) ++c;
      colour[p] = c;
      if (static_cast<std::size_t>(c) >= members.size()) members.resize(static_cast<std::size_t>(c) + 1);
      members[static_cast<std::size_t>(c)].push_back(static_cast<int>(p));
    }
  }

  Energies e = forces(xs, fs);
  double maxf = 0;
  double fnorm = norms(fs, maxf);
  r.max_force = maxf;
  Progress progress("coarse relax (Newton)", 0, 0.0, o.quiet);
  SoA xp = xs, fp, fm, trial, ftrial;
  fp.resize(n);
  fm.resize(n);
  ftrial.resize(n);
  double* coord[3] = {nullptr, nullptr, nullptr};
  for (int it = 0; it < o.max_iterations && r.max_force >= o.force_tolerance; ++it) {
    // Jacobian J = dF/dx by coloured central differences.
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(n * 3 * 60);
    for (const auto& group : members)
      for (int d = 0; d < 3; ++d) {
        xp = xs;
        coord[0] = xp.x.data(), coord[1] = xp.y.data(), coord[2] = xp.z.data();
        for (int p : group) coord[d][p] += o.fd_step;
        forces(xp, fp);
        for (int p : group) coord[d][p] -= 2 * o.fd_step;
        forces(xp, fm);
        for (int p : group) {
          const Eigen::Index col = 3 * p + d;
          for (int i : deps[static_cast<std::size_t>(p)]) {
            const double inv = 0.5 / o.fd_step;
            triplets.emplace_back(3 * i + 0, col, (fp.x[i] - fm.x[i]) * inv);
            triplets.emplace_back(3 * i + 1, col, (fp.y[i] - fm.y[i]) * inv);
            triplets.emplace_back(3 * i + 2, col, (fp.z[i] - fm.z[i]) * inv);
          }
        }
      }
    Eigen::SparseMatrix<double> J(dim, dim);
    J.setFromTriplets(triplets.begin(), triplets.end());
    J.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(J);
    if (lu.info() != Eigen::Success) break;  // singular: leave it to the dynamics
    Eigen::VectorXd rhs(dim);
    for (std::size_t i = 0; i < n; ++i) rhs(3 * i) = -fs.x[i], rhs(3 * i + 1) = -fs.y[i], rhs(3 * i + 2) = -fs.z[i];
    const Eigen::VectorXd dx = lu.solve(rhs);  // F(x + dx) ~ F + J dx = 0
    if (lu.info() != Eigen::Success || !dx.allFinite()) break;
    double dmax = 0;
    for (std::size_t i = 0; i < n; ++i)
      dmax = std::max(dmax, dx(3 * i) * dx(3 * i) + dx(3 * i + 1) * dx(3 * i + 1) + dx(3 * i + 2) * dx(3 * i + 2));
    dmax = std::sqrt(dmax);
    double alpha = dmax > o.max_move ? o.max_move / dmax : 1.0;
    bool accepted = false;
    for (int back = 0; back < 12 && !accepted; ++back, alpha *= 0.5) {
      trial = xs;
      for (std::size_t i = 0; i < n; ++i) {
        trial.x[i] += alpha * dx(3 * i);
        trial.y[i] += alpha * dx(3 * i + 1);
        trial.z[i] += alpha * dx(3 * i + 2);
      }
      Energies et;
      try {
        et = forces(trial, ftrial);
      } catch (const Error&) {
        continue;
      }
      double tmax = 0;
      const double tnorm = norms(ftrial, tmax);
      if (tnorm < (1 - 1e-4 * alpha) * fnorm) {
        xs = trial;
        fs = ftrial;
        fnorm = tnorm;
        r.max_force = tmax;
        e = et;
        accepted = true;
      }
    }
    r.iterations = it + 1;
    progress.update(it + 1, r.max_force, "max |F| (eV/A)", true);
    if (!accepted) break;
  }
  r.converged = r.max_force < o.force_tolerance;
  r.energy = e;
  from_soa(xs, sys.state.x);
  for (Vec3& v : sys.state.v) v = {};
  return r;
}

}  // namespace delam::coarse
