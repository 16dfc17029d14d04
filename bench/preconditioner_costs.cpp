// Issue 14: what each candidate preconditioner of the implicit step costs, in force evaluations
// of the same sheet, and how many conjugate-gradient iterations it leaves. Not an integrator.
//
// The implicit (backward Euler) step solves (c I - J) d = R with J = dF/dx (eV/A^2, 3N x 3N,
// symmetrized here) and c = M/h^2 + gamma/h (eV/A^2) for a step h. At the sheet's state (flat,
// or POSITIONS_IN: N lines "x y z" in A, as implicit_feasibility writes them) and for
// h = 10^2 .. 10^5 dt, this measures on one thread:
//   - one force evaluation F(x) (the unit of cost; median of 101);
//   - the assembled J: non-zeros, one sparse product J v (median of 51);
//   - CHOLMOD simplicial and supernodal LLT of c I - J (at h = 10^3 dt only) with the AMD, METIS
//     and CHOLMOD nested-dissection orderings: non-zeros of L, factorization (median of 3) and
//     one solve (two triangular solves, median of 21);
//   - hypre BoomerAMG (systems AMG, 3 functions interleaved): setup, one V-cycle, and the
//     iterations of AMG-preconditioned CG to a relative residual of 1e-3 (the tolerance of the
//     implicit bench's inexact Newton) for a random right-hand side; the same for Jacobi;
//   - with POSITIONS_IN, the iterations of CG preconditioned by the exact factorization of the
//     flat sheet's c I - J_flat (a proxy for a Fourier preconditioner of the lattice).
// One JSON object per line on stdout.
//
// With --analyze-only (the flat sheet, for sheets too large to factorize here): the force
// evaluation, J, and CHOLMOD's symbolic analysis with METIS only: non-zeros of L and the
// factorization's flop count, from which the factorization's cost is extrapolated.
//
// usage: delam_bench_preconditioner_costs SCENARIO.toml [POSITIONS_IN | --analyze-only]
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <fmt/format.h>
#include <mpi.h>

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "delam/coarse/force_field.hpp"
#include "delam/coarse/model.hpp"
#include "delam/common/units.hpp"
#include "delam/scenario/scenario.hpp"
#include "implicit_support.hpp"

namespace {

using namespace delam;
using namespace delam::coarse;
using Clock = std::chrono::steady_clock;
using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// Median wall time (s) of `repeats` calls of f.
double median_seconds(int repeats, const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + repeats / 2, t.end());
  return t[static_cast<std::size_t>(repeats / 2)];
}

/// A (row-major, square) as a hypre ParCSR matrix on one rank.
struct HypreMatrix {
  HYPRE_IJMatrix ij = nullptr;
  HYPRE_ParCSRMatrix par = nullptr;
  explicit HypreMatrix(const SpMat& a) {
    const auto rows = static_cast<HYPRE_BigInt>(a.rows());
    HYPRE_IJMatrixCreate(MPI_COMM_WORLD, 0, rows - 1, 0, rows - 1, &ij);
    HYPRE_IJMatrixSetObjectType(ij, HYPRE_PARCSR);
    HYPRE_IJMatrixInitialize(ij);
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      std::vector<HYPRE_BigInt> cols;
      std::vector<HYPRE_Real> vals;
      for (SpMat::InnerIterator it(a, r); it; ++it)
        cols.push_back(static_cast<HYPRE_BigInt>(it.col())), vals.push_back(it.value());
      auto ncols = static_cast<HYPRE_Int>(cols.size());
      auto row = static_cast<HYPRE_BigInt>(r);
      HYPRE_IJMatrixSetValues(ij, 1, &ncols, &row, cols.data(), vals.data());
    }
    HYPRE_IJMatrixAssemble(ij);
    HYPRE_IJMatrixGetObject(ij, reinterpret_cast<void**>(&par));
  }
  ~HypreMatrix() { HYPRE_IJMatrixDestroy(ij); }
  HypreMatrix(const HypreMatrix&) = delete;
  HypreMatrix& operator=(const HypreMatrix&) = delete;
};

/// A hypre ParVector of `values` on one rank.
struct HypreVector {
  HYPRE_IJVector ij = nullptr;
  HYPRE_ParVector par = nullptr;
  explicit HypreVector(const Eigen::VectorXd& values) {
    const auto rows = static_cast<HYPRE_BigInt>(values.size());
    HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, rows - 1, &ij);
    HYPRE_IJVectorSetObjectType(ij, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(ij);
    std::vector<HYPRE_BigInt> idx(static_cast<std::size_t>(rows));
    for (HYPRE_BigInt i = 0; i < rows; ++i) idx[static_cast<std::size_t>(i)] = i;
    HYPRE_IJVectorSetValues(ij, static_cast<HYPRE_Int>(rows), idx.data(), values.data());
    HYPRE_IJVectorAssemble(ij);
    HYPRE_IJVectorGetObject(ij, reinterpret_cast<void**>(&par));
  }
  ~HypreVector() { HYPRE_IJVectorDestroy(ij); }
  HypreVector(const HypreVector&) = delete;
  HypreVector& operator=(const HypreVector&) = delete;
};

/// BoomerAMG for a 3-component elasticity-like system (hypre's recommended settings for
/// systems: HMIS coarsening, extended+i interpolation truncated to 4, l1 Gauss-Seidel).
HYPRE_Solver make_amg(double strong_threshold) {
  HYPRE_Solver amg = nullptr;
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetNumFunctions(amg, 3);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10);
  HYPRE_BoomerAMGSetInterpType(amg, 6);
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetRelaxType(amg, 8);
  HYPRE_BoomerAMGSetStrongThreshold(amg, strong_threshold);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  return amg;
}

struct PcgResult {
  int iterations = 0;
  double relative_residual = 0, solve_s = 0;
};

/// CG on A x = b to |r| / |b| <= 1e-3 (two-norm) with the given hypre preconditioner.
PcgResult hypre_pcg(const HypreMatrix& a, const HypreVector& b, HYPRE_Solver precond,
                    HYPRE_PtrToParSolverFcn solve, HYPRE_PtrToParSolverFcn setup, int max_iter,
                    Eigen::Index dim) {
  HYPRE_Solver pcg = nullptr;
  HYPRE_ParCSRPCGCreate(MPI_COMM_WORLD, &pcg);
  HYPRE_ParCSRPCGSetTol(pcg, 1e-3);
  HYPRE_ParCSRPCGSetTwoNorm(pcg, 1);
  HYPRE_ParCSRPCGSetMaxIter(pcg, max_iter);
  HYPRE_ParCSRPCGSetPrecond(pcg, solve, setup, precond);
  HypreVector x(Eigen::VectorXd::Zero(dim));
  HYPRE_ParCSRPCGSetup(pcg, a.par, b.par, x.par);
  const auto t0 = Clock::now();
  HYPRE_ParCSRPCGSolve(pcg, a.par, b.par, x.par);
  PcgResult r;
  r.solve_s = std::chrono::duration<double>(Clock::now() - t0).count();
  HYPRE_ParCSRPCGGetNumIterations(pcg, &r.iterations);
  HYPRE_ParCSRPCGGetFinalRelativeResidualNorm(pcg, &r.relative_residual);
  HYPRE_ParCSRPCGDestroy(pcg);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.toml [POSITIONS_IN | --analyze-only]\n", argv[0]);
    return 2;
  }
  const scenario::Scenario s = scenario::read_scenario(argv[1]);
  System sys = build_flat_sheet(s);
  const std::size_t n = sys.state.x.size();
  const bool analyze_only = argc == 3 && std::string(argv[2]) == "--analyze-only";
  const bool draped = argc == 3 && !analyze_only;
  if (draped) {
    std::ifstream in(argv[2]);
    if (!in) {
      std::fprintf(stderr, "%s: cannot be read\n", argv[2]);
      return 1;
    }
    std::size_t i = 0;
    for (double px, py, pz; in >> px >> py >> pz; ++i)
      if (i < n) sys.state.x[i] = Vec3{px, py, pz};
    if (!in.eof() || i != n) {
      std::fprintf(stderr, "%s: %zu positions, the scenario has %zu particles\n", argv[2], i, n);
      return 1;
    }
  }
  MPI_Init(&argc, &argv);  // hypre's ParCSR objects live on a communicator, here one rank
  HYPRE_Init();
  auto ff = make_force_field(sys, 1);
  const double mass = sys.model.mass / metal::ftm2v, gamma = sys.model.damping;
  const double dt = sys.model.timestep;
  const bench::Colouring col = bench::colour_terms(sys.topology, n);
  auto forces = [&](const SoA& x, SoA& f) { ff->compute(x, f); };
  const SoA x = to_soa(sys.state.x);
  SoA f;
  f.resize(n);
  const double t_force = median_seconds(101, [&] { forces(x, f); });
  const auto t_jac = Clock::now();
  const Eigen::SparseMatrix<double> j_col = bench::fd_jacobian(col, x, 1e-5, forces);
  const double t_fd_jacobian = std::chrono::duration<double>(Clock::now() - t_jac).count();
  const Eigen::SparseMatrix<double> j_sym =
      0.5 * (j_col + Eigen::SparseMatrix<double>(j_col.transpose()));
  if (analyze_only) {
    const double h = 1e3 * dt, c = mass / (h * h) + gamma / h;
    Eigen::SparseMatrix<double> identity(j_sym.rows(), j_sym.rows());
    identity.setIdentity();
    Eigen::SparseMatrix<double> a = c * identity - j_sym;
    a.makeCompressed();
    Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> llt;
    llt.setMode(Eigen::CholmodSupernodalLLt);
    llt.cholmod().nmethods = 1;
    llt.cholmod().method[0].ordering = CHOLMOD_METIS;
    const auto t0 = Clock::now();
    llt.analyzePattern(a);
    fmt::print(
        "{{\"particles\": {}, \"unknowns\": {}, \"force_s\": {:.3e}, \"jacobian_nonzeros\": {}, "
        "\"metis_analyze_s\": {:.1f}, \"L_nonzeros\": {:.0f}, \"factor_flops\": {:.4g}}}\n",
        n, a.rows(), t_force, j_sym.nonZeros(),
        std::chrono::duration<double>(Clock::now() - t0).count(), llt.cholmod().lnz,
        llt.cholmod().fl);
    HYPRE_Finalize();
    MPI_Finalize();
    return 0;
  }
  const SpMat j = j_sym;
  // The flat sheet's Jacobian: translation-invariant away from the edges, so a preconditioner
  // built from it could be applied by FFT; how many iterations it leaves at the draped state.
  const Eigen::SparseMatrix<double> j_flat = [&] {
    if (!draped) return Eigen::SparseMatrix<double>();
    const System flat = build_flat_sheet(s);
    const Eigen::SparseMatrix<double> jf =
        bench::fd_jacobian(col, to_soa(flat.state.x), 1e-5, forces);
    return Eigen::SparseMatrix<double>(0.5 * (jf + Eigen::SparseMatrix<double>(jf.transpose())));
  }();
  const auto dim = j.rows();
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::VectorXd b(dim), y(dim);
  for (Eigen::Index k = 0; k < dim; ++k) b(k) = uniform(rng);
  const double t_spmv = median_seconds(51, [&] { y.noalias() = j * b; });
  fmt::print(
      "{{\"particles\": {}, \"unknowns\": {}, \"force_s\": {:.3e}, \"colours\": {}, "
      "\"fd_jacobian_s\": {:.3f}, \"jacobian_nonzeros\": {}, \"nonzeros_per_row\": {:.1f}, "
      "\"spmv_s\": {:.3e}, \"spmv_in_force_evaluations\": {:.2f}}}\n",
      n, dim, t_force, col.members.size(), t_fd_jacobian, j.nonZeros(),
      static_cast<double>(j.nonZeros()) / static_cast<double>(dim), t_spmv, t_spmv / t_force);
  std::fflush(stdout);

  const Eigen::SparseMatrix<double> identity = [&] {
    Eigen::SparseMatrix<double> i(dim, dim);
    i.setIdentity();
    return i;
  }();
  for (const double h_dt : {1e2, 1e3, 1e4, 1e5}) {
    const double h = h_dt * dt, c = mass / (h * h) + gamma / h;
    Eigen::SparseMatrix<double> a = c * identity - j_sym;
    a.makeCompressed();
    std::string out = fmt::format("{{\"h_dt\": {:.0f}, \"c_eV_A2\": {:.4g}", h_dt, c);
    if (h_dt == 1e3) {  // c changes neither the pattern nor the cost of the factorization
      for (const int ordering : {CHOLMOD_AMD, CHOLMOD_METIS, CHOLMOD_NESDIS})
        for (const bool supernodal : {false, true}) {
          Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> llt;
          llt.setMode(supernodal ? Eigen::CholmodSupernodalLLt : Eigen::CholmodSimplicialLLt);
          llt.cholmod().nmethods = 1;
          llt.cholmod().method[0].ordering = ordering;
          llt.cholmod().postorder = 1;
          llt.analyzePattern(a);
          const double lnz = llt.cholmod().lnz;
          const double t_factor = median_seconds(3, [&] { llt.factorize(a); });
          const bool spd = llt.info() == Eigen::Success;
          Eigen::VectorXd xs;
          const double t_solve = spd ? median_seconds(21, [&] { xs = llt.solve(b); }) : 0.0;
          out += fmt::format(
              ", \"cholmod_{}_{}\": {{\"spd\": {}, \"L_nonzeros\": {:.0f}, \"factor_s\": {:.3e}, "
              "\"factor_in_force_evaluations\": {:.0f}, \"solve_s\": {:.3e}, "
              "\"solve_in_force_evaluations\": {:.1f}}}",
              supernodal ? "supernodal" : "simplicial",
              ordering == CHOLMOD_AMD     ? "amd"
              : ordering == CHOLMOD_METIS ? "metis"
                                          : "nesdis",
              spd, lnz, t_factor, t_factor / t_force, t_solve, t_solve / t_force);
        }
    }
    const SpMat a_rows = a;
    const HypreMatrix ha(a_rows);
    const HypreVector hb(b);
    for (const double theta : {0.25, 0.5, 0.8}) {
      HYPRE_Solver amg = make_amg(theta);
      HypreVector hx(Eigen::VectorXd::Zero(dim));
      const auto t0 = Clock::now();
      HYPRE_BoomerAMGSetup(amg, ha.par, hb.par, hx.par);
      const double t_setup = std::chrono::duration<double>(Clock::now() - t0).count();
      const double t_cycle =
          median_seconds(11, [&] { HYPRE_BoomerAMGSolve(amg, ha.par, hb.par, hx.par); });
      const PcgResult r =
          hypre_pcg(ha, hb, amg, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup, 2000, dim);
      out += fmt::format(
          ", \"amg_theta_{}\": {{\"setup_s\": {:.3e}, "
          "\"setup_in_force_evaluations\": {:.0f}, \"vcycle_s\": {:.3e}, "
          "\"vcycle_in_force_evaluations\": {:.1f}, \"pcg_iterations\": {}, "
          "\"relative_residual\": {:.2e}}}",
          theta, t_setup, t_setup / t_force, t_cycle, t_cycle / t_force, r.iterations,
          r.relative_residual);
      HYPRE_BoomerAMGDestroy(amg);
    }
    if (draped) {  // CG on the draped state's c I - J, preconditioned by the flat sheet's
      Eigen::SparseMatrix<double> a_flat = c * identity - j_flat;
      a_flat.makeCompressed();
      Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> flat_llt;
      flat_llt.setMode(Eigen::CholmodSimplicialLLt);
      flat_llt.compute(a_flat);
      Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                               bench::KeptPreconditioner>
          cg;
      cg.setTolerance(1e-3);
      cg.setMaxIterations(5000);
      cg.compute(a);
      cg.preconditioner().apply = [&](const Eigen::VectorXd& v) {
        return Eigen::VectorXd(flat_llt.solve(v));
      };
      const Eigen::VectorXd xf = cg.solve(b);
      out += fmt::format(
          ", \"flat_sheet_factor\": {{\"spd\": {}, \"pcg_iterations\": {}, "
          "\"relative_residual\": {:.2e}}}",
          flat_llt.info() == Eigen::Success, cg.iterations(), cg.error());
    }
    const PcgResult jac =
        hypre_pcg(ha, hb, nullptr, HYPRE_ParCSRDiagScale, HYPRE_ParCSRDiagScaleSetup, 20000, dim);
    out += fmt::format(", \"jacobi\": {{\"pcg_iterations\": {}, \"relative_residual\": {:.2e}}}}}",
                       jac.iterations, jac.relative_residual);
    fmt::print("{}\n", out);
    std::fflush(stdout);
  }
  HYPRE_Finalize();
  MPI_Finalize();
  return 0;
}
