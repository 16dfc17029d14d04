// Feasibility experiment for issue 14 (an implicit integrator), not an integrator of delam:
// backward Euler on the damped dynamics, then genuine damped criterion chunks; prints what the
// step sizes, Newton iterations and force evaluations were, and writes the final positions.
//
//   M x'' + gamma x' = F(x),  M = mass / ftm2v (eV ps^2/A^2), gamma (eV ps/A^2), F (eV/A)
//   step h (ps): find D = x_{n+1} - x_n with  R(D) = F(x_n + D) + (M/h) v_n - c D = 0,
//   c = M/h^2 + gamma/h;  Newton: (c I - J) d = R,  J = dF/dx (3N x 3N, symmetric here);
//   v_{n+1} = D / h.
//
// J comes from coloured central differences of the force field (each colour's particles share
// no term, so one pair of force evaluations per colour and axis gives their columns): exact to
// O(fd^2), but 6 x colours force evaluations per Jacobian. That is the cost an analytic
// Hessian would remove; the experiment measures everything else. The solve is CHOLMOD's
// simplicial LLT (LDLT where c I - J is indefinite).
//
// Step control: the local error estimate |D - h v_n| / 2 (the backward Euler step against the
// explicit one) must stay below ERROR_A in every coordinate; h grows by <= 2x per accepted step
// and shrinks on a rejected one. The implicit phase ends when the velocity, kept for one
// criterion chunk, would move no particle more than HANDOVER_A; the damped protocol then runs
// from that state (positions and velocities) until its own criterion holds.
//
// usage: delam_bench_implicit_feasibility SCENARIO.toml ERROR_A HANDOVER_A
//                                         full|modified|krylov|krylov-ic [POSITIONS_OUT]
//   full: a fresh Jacobian at every Newton iterate; modified: one Jacobian per step, at x_n;
//   krylov: inexact Newton-Krylov. (c I - J(x)) d = R is solved by preconditioned conjugate
//   gradients with matrix-free products, J v = (F(x + e v) - F(x)) / e (one force evaluation
//   each, e |v|_inf = FD). The preconditioner is a CHOLMOD factorization of c_P I - J_P, kept
//   over steps: refactorized (same J_P) when c leaves [c_P / 2, 2 c_P], and J_P recomputed at the
//   iterate when PCG does not reach its tolerance (1e-3) in kMaxCg = 40 iterations (or c_P I - J_P
//   is indefinite, where PCG does not apply: that iteration is solved directly by LDLT).
//   krylov-ic: the same with Eigen's IncompleteCholesky (zero-fill-in beyond its default, AMD
//   ordering, diagonal shift where needed) of c_P I - J_P in place of the CHOLMOD factorization.
// DELAM_BENCH_SUPERNODAL=1 in the environment: CHOLMOD's supernodal LLT instead of the simplicial
// one (worth it only with an optimized BLAS, e.g. LD_LIBRARY_PATH=.../openblas-pthread).
#include <fmt/format.h>

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "delam/coarse/force_field.hpp"
#include "delam/coarse/model.hpp"
#include "delam/coarse/protocol.hpp"
#include "delam/common/units.hpp"
#include "delam/scenario/scenario.hpp"
#include "implicit_support.hpp"

/// (c I - J) as a matrix-free operator for Eigen's ConjugateGradient (Eigen's documented
/// "matrix-free solvers" pattern): apply(v, y) sets y = c v - J v, vectors of 3N (A).
class ImplicitOperator;
namespace Eigen::internal {
template <>
struct traits<ImplicitOperator> : public traits<Eigen::SparseMatrix<double>> {};
}  // namespace Eigen::internal

class ImplicitOperator : public Eigen::EigenBase<ImplicitOperator> {
 public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum {
    ColsAtCompileTime = Eigen::Dynamic,
    MaxColsAtCompileTime = Eigen::Dynamic,
    IsRowMajor = false
  };
  Eigen::Index rows() const { return size; }
  Eigen::Index cols() const { return size; }
  template <typename Rhs>
  Eigen::Product<ImplicitOperator, Rhs, Eigen::AliasFreeProduct> operator*(
      const Eigen::MatrixBase<Rhs>& x) const {
    return Eigen::Product<ImplicitOperator, Rhs, Eigen::AliasFreeProduct>(*this, x.derived());
  }
  Eigen::Index size = 0;
  std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)> apply;
};

namespace Eigen::internal {
template <typename Rhs>
struct generic_product_impl<ImplicitOperator, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<ImplicitOperator, Rhs,
                                generic_product_impl<ImplicitOperator, Rhs>> {
  using Scalar = typename Product<ImplicitOperator, Rhs>::Scalar;
  template <typename Dest>
  static void scaleAndAddTo(Dest& dst, const ImplicitOperator& lhs, const Rhs& rhs,
                            const Scalar& alpha) {
    Eigen::VectorXd y(lhs.size);
    lhs.apply(Eigen::VectorXd(rhs), y);
    dst.noalias() += alpha * y;
  }
};
}  // namespace Eigen::internal

namespace {

using namespace delam;
using namespace delam::coarse;
using Clock = std::chrono::steady_clock;
using SpMat = Eigen::SparseMatrix<double>;
using bench::coord;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr,
                 "usage: %s SCENARIO.toml ERROR_A HANDOVER_A full|modified|krylov|krylov-ic "
                 "[POSITIONS_OUT]\n",
                 argv[0]);
    return 2;
  }
  const std::string mode = argv[4];
  if (mode != "full" && mode != "modified" && mode != "krylov" && mode != "krylov-ic") {
    std::fprintf(stderr, "%s: unknown mode '%s' (full|modified|krylov|krylov-ic)\n", argv[0],
                 argv[4]);
    return 2;
  }
  const scenario::Scenario s = scenario::read_scenario(argv[1]);
  const double error_tol = std::stod(argv[2]), handover = std::stod(argv[3]);
  const bool full_newton = mode == "full", incomplete = mode == "krylov-ic";
  const bool krylov = mode == "krylov" || incomplete;
  constexpr int kMaxNewton = 12;
  // A, largest Newton correction of a converged step (DELAM_BENCH_NEWTON_TOL overrides it)
  const char* newton_tol_env = std::getenv("DELAM_BENCH_NEWTON_TOL");
  const double kNewtonTol = newton_tol_env ? std::stod(newton_tol_env) : 1e-5;
  constexpr double kFd = 1e-5;           // A, finite-difference displacement
  constexpr int kMaxCg = 40;             // PCG iterations before the preconditioner is refreshed
  constexpr double kCgTolerance = 1e-3;  // PCG relative residual (inexact Newton)

  System sys = build_flat_sheet(s);
  const std::size_t n = sys.state.x.size();
  const auto dim = static_cast<Eigen::Index>(3 * n);
  auto ff = make_force_field(sys, 1);
  const double mass = sys.model.mass / metal::ftm2v, gamma = sys.model.damping;
  const double dt = sys.model.timestep;
  const bench::Colouring col = bench::colour_terms(sys.topology, n);
  fmt::print("{} particles, {} colours ({} force evaluations per Jacobian), m/gamma = {:.4g} ps\n",
             n, col.members.size(), 6 * col.members.size(), mass / gamma);

  long n_force = 0, n_jacobian = 0, n_factor = 0, n_indefinite = 0, n_newton = 0;
  long accepted = 0, rejected_newton = 0, rejected_error = 0;
  long n_matvec = 0, n_cg = 0, n_refresh = 0, n_refactor = 0, n_force_jacobian = 0;
  double t_force = 0, t_factor = 0, t_cholmod = 0;
  auto forces = [&](const SoA& x, SoA& f) {
    const auto t0 = Clock::now();
    ++n_force;
    ff->compute(x, f);
    t_force += seconds_since(t0);
  };
  auto jacobian = [&](const SoA& x0) {
    ++n_jacobian;
    n_force_jacobian += 6 * static_cast<long>(col.members.size());
    return bench::fd_jacobian(col, x0, kFd, forces);
  };

  const auto t_start = Clock::now();
  SoA x = to_soa(sys.state.x), v, xt, ft;
  v.resize(n), ft.resize(n);
  v.fill(0);
  SpMat identity(dim, dim);
  identity.setIdentity();
  // Simplicial by default: with Debian's reference BLAS the supernodal LLT was 2.4x slower at
  // 2,016 unknowns; DELAM_BENCH_SUPERNODAL=1 selects it (for an optimized BLAS).
  const char* supernodal_env = std::getenv("DELAM_BENCH_SUPERNODAL");
  const bool supernodal = supernodal_env && std::string(supernodal_env) == "1";
  Eigen::CholmodDecomposition<SpMat> llt;
  Eigen::CholmodSimplicialLDLT<SpMat> ldlt;
  llt.setMode(supernodal ? Eigen::CholmodSupernodalLLt : Eigen::CholmodSimplicialLLt);
  // DELAM_BENCH_ORDERING=metis: METIS nested dissection only (CHOLMOD's default tries AMD first
  // and keeps it here: 5.15 M non-zeros in L against METIS's 4.03 M on two-particles.toml)
  const char* ordering_env = std::getenv("DELAM_BENCH_ORDERING");
  const bool metis = ordering_env && std::string(ordering_env) == "metis";
  if (metis)
    for (auto* common : {&llt.cholmod(), &ldlt.cholmod()})
      common->nmethods = 1, common->method[0].ordering = CHOLMOD_METIS;
  fmt::print("factorization: CHOLMOD {} LLT, {} ordering; Newton tolerance {:g} A\n",
             supernodal ? "supernodal" : "simplicial", metis ? "METIS" : "CHOLMOD's default",
             kNewtonTol);
  // krylov-ic: incomplete Cholesky (Eigen's, AMD ordering; it shifts the diagonal until the
  // factorization exists, so the preconditioner is always positive definite)
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> ic;
  bool analysed = false, indefinite = false;
  auto factorize = [&](const SpMat& j, double c) {
    const auto t0 = Clock::now();
    SpMat jt = j.transpose();
    SpMat a = c * identity - 0.5 * (j + jt);
    a.makeCompressed();
    if (incomplete) {
      const auto t1 = Clock::now();
      ic.compute(a);
      t_cholmod += seconds_since(t1);
      indefinite = false;
      ++n_factor;
      t_factor += seconds_since(t0);
      return;
    }
    if (!analysed) llt.analyzePattern(a), ldlt.analyzePattern(a), analysed = true;
    const auto t1 = Clock::now();
    llt.factorize(a);
    t_cholmod += seconds_since(t1);
    indefinite = llt.info() != Eigen::Success;
    if (indefinite) ldlt.factorize(a), ++n_indefinite;
    ++n_factor;
    t_factor += seconds_since(t0);
  };
  double h = 20 * dt, t = 0, asymmetry = 0;
  Eigen::VectorXd step(dim), residual(dim);
  SpMat j_start;  // the Jacobian at x_n, kept over rejected attempts of the same step
  bool j_start_current = false;
  // krylov: the preconditioner's Jacobian and shift, kept over steps
  SpMat j_p;
  double c_p = 0;
  ImplicitOperator op;
  op.size = dim;
  SoA xp, fp;
  xp.resize(n), fp.resize(n);
  Eigen::ConjugateGradient<ImplicitOperator, Eigen::Lower | Eigen::Upper, bench::KeptPreconditioner>
      cg;
  cg.setTolerance(kCgTolerance);
  cg.setMaxIterations(kMaxCg);
  double shift = 0;  // c of the step being solved
  // y = shift v - J(xt) v by a forward difference about xt, whose forces are ft
  op.apply = [&](const Eigen::VectorXd& u, Eigen::VectorXd& y) {
    ++n_matvec;
    const double umax = u.cwiseAbs().maxCoeff();
    if (!(umax > 0)) {
      y.setZero();
      return;
    }
    const double e = kFd / umax;
    xp = xt;
    for (Eigen::Index k = 0; k < dim; ++k) coord(xp, static_cast<std::size_t>(k)) += e * u(k);
    forces(xp, fp);
    for (Eigen::Index k = 0; k < dim; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      y(k) = shift * u(k) - (coord(fp, kk) - coord(ft, kk)) / e;
    }
  };
  cg.compute(op);  // keeps a reference to op; nothing is computed for a matrix-free operator
  if (incomplete)
    cg.preconditioner().apply = [&](const Eigen::VectorXd& b) {
      return Eigen::VectorXd(ic.solve(b));
    };
  else
    cg.preconditioner().apply = [&](const Eigen::VectorXd& b) {
      return Eigen::VectorXd(llt.solve(b));
    };
  SpMat j;
  while (true) {
    const double c = mass / (h * h) + gamma / h;
    shift = c;
    for (Eigen::Index k = 0; k < dim; ++k) step(k) = h * coord(v, static_cast<std::size_t>(k));
    if (krylov) {
      if (c_p == 0) {
        j_p = jacobian(x), factorize(j_p, c), c_p = c;
      } else if (c > 2 * c_p || c < 0.5 * c_p) {
        factorize(j_p, c), c_p = c, ++n_refactor;
      }
    } else {
      if (!j_start_current) j_start = jacobian(x), j_start_current = true;
      j = j_start;
      factorize(j, c);
    }
    bool converged = false;
    int it = 0;
    for (; it < kMaxNewton; ++it) {
      xt = x;
      bool below = false;
      for (Eigen::Index k = 0; k < dim; ++k) {
        coord(xt, static_cast<std::size_t>(k)) += step(k);
        below |= k % 3 == 2 && !(coord(xt, static_cast<std::size_t>(k)) > 0);
      }
      if (below) break;  // the substrate plane is a hard error of the force field
      if (full_newton && it > 0) j = jacobian(xt), factorize(j, c);
      forces(xt, ft);
      for (Eigen::Index k = 0; k < dim; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        residual(k) = coord(ft, kk) + (mass / h) * coord(v, kk) - c * step(k);
      }
      Eigen::VectorXd d;
      if (!krylov) {
        d = indefinite ? Eigen::VectorXd(ldlt.solve(residual))
                       : Eigen::VectorXd(llt.solve(residual));
      } else {
        bool solved = false;
        for (int attempt = 0; attempt < 2 && !solved; ++attempt) {
          if (attempt == 1) j_p = jacobian(xt), factorize(j_p, c), c_p = c, ++n_refresh;
          if (indefinite) {
            d = ldlt.solve(residual);
            solved = true;
          } else {
            d = cg.solve(residual);
            n_cg += cg.iterations();
            solved = cg.info() == Eigen::Success;
          }
        }
        if (!solved) break;
      }
      step += d;
      ++n_newton;
      if (d.cwiseAbs().maxCoeff() < kNewtonTol) {
        converged = true;
        break;
      }
    }
    double err = 0;
    if (converged)
      for (Eigen::Index k = 0; k < dim; ++k)
        err = std::max(err, 0.5 * std::abs(step(k) - h * coord(v, static_cast<std::size_t>(k))));
    if (!converged || err > error_tol) {
      (converged ? rejected_error : rejected_newton) += 1;
      h *= converged ? std::max(0.3, 0.9 * std::sqrt(error_tol / err)) : 0.4;
      if (h < dt) {
        fmt::print("the step fell below dt at t = {:.3f} ps: stopped\n", t);
        return 1;
      }
      continue;
    }
    double vmax = 0, dmax = 0;
    for (Eigen::Index k = 0; k < dim; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      coord(x, kk) += step(k);
      coord(v, kk) = step(k) / h;
      dmax = std::max(dmax, std::abs(step(k)));
    }
    for (std::size_t i = 0; i < n; ++i)
      vmax = std::max(vmax, std::sqrt(v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i]));
    t += h;
    ++accepted;
    j_start_current = false;
    const double chunk_move = vmax * 10000 * dt;  // at this velocity, over one criterion chunk
    if (accepted % 10 == 0 || chunk_move < handover)
      fmt::print(
          "step {} t {:.2f} ps ({:.0f} dt) h {:.1f} dt, {} Newton, max move {:.3g} A, "
          "error {:.3g} A, chunk move {:.3g} A, {} force evaluations ({} in Jacobians), {} "
          "factorizations, {:.1f} s\n",
          accepted, t, t / dt, h / dt, it + 1, dmax, err, chunk_move, n_force, n_force_jacobian,
          n_factor, seconds_since(t_start));
    if (chunk_move < handover) {
      if (krylov) j = j_p;
      SpMat jt = j.transpose();
      asymmetry = (j - jt).norm() / j.norm();
      break;
    }
    h *= std::max(0.5, err > 0 ? std::min(2.0, 0.9 * std::sqrt(error_tol / err)) : 2.0);
  }
  const double t_implicit = seconds_since(t_start);
  from_soa(x, sys.state.x);
  from_soa(v, sys.state.v);
  ProtocolOptions po;
  po.quiet = true;
  const auto t_tail = Clock::now();
  const ProtocolResult tail = run_damped_protocol(sys, po);
  fmt::print(
      "{{\"implicit\": {{\"wall_s\": {:.3f}, \"t_ps\": {:.3f}, \"t_dt\": {:.0f}, \"steps\": {}, "
      "\"rejected_newton\": {}, \"rejected_error\": {}, \"newton_iterations\": {}, "
      "\"jacobians\": {}, \"factorizations\": {}, \"indefinite\": {}, \"force_evaluations\": {}, "
      "\"force_s\": {:.3f}, \"factor_s\": {:.3f}, \"cholmod_factorize_s\": {:.3f}, "
      "\"jacobian_asymmetry\": {:.3g}, \"mode\": \"{}\", \"jacobian_force_evaluations\": {}, "
      "\"matvecs\": {}, \"cg_iterations\": {}, \"preconditioner_refreshes\": {}, "
      "\"preconditioner_refactorizations\": {}}}, "
      "\"damped_tail\": {{\"steps\": {}, \"criterion_met\": {}, \"wall_s\": {:.3f}}}, "
      "\"energy_eV\": {{\"potential\": {:.12g}, \"bond\": {:.12g}, \"improper\": {:.12g}, "
      "\"adhesion\": {:.12g}}}, \"total_wall_s\": {:.3f}}}\n",
      t_implicit, t, t / dt, accepted, rejected_newton, rejected_error, n_newton, n_jacobian,
      n_factor, n_indefinite, n_force, t_force, t_factor, t_cholmod, asymmetry, mode,
      n_force_jacobian, n_matvec, n_cg, n_refresh, n_refactor, tail.steps, tail.criterion_met,
      seconds_since(t_tail), tail.energy.potential(), tail.energy.bond, tail.energy.improper,
      tail.energy.adhesion, seconds_since(t_start));
  if (argc > 5) {
    std::FILE* out = std::fopen(argv[5], "w");
    if (!out) return 1;
    for (const Vec3& p : sys.state.x) std::fprintf(out, "%.10f %.10f %.10f\n", p.x, p.y, p.z);
    std::fclose(out);
  }
  return 0;
}
