// The scalar height-field model (paper Appendix B): its discretisation against a manufactured
// closed-form solution (second-order convergence), the matrix against the energy it is the
// Hessian of, free-edge invariances, and the attachment iteration (terminates, is idempotent,
// every site ends on the branch its height selects); the [scalar] table and its reference file.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "delam/common/error.hpp"
#include "delam/scalar/model.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::test {
namespace {

using scalar::Attachment;
using scalar::Grid;
using scalar::Material;

Grid grid(int n, double a, bool periodic) {
  Grid g;
  g.nx = g.ny = n;
  g.a = a;
  g.periodic = periodic;
  return g;
}

// Manufactured solution: z = h exp(-r^2/w^2) on a periodic sheet much larger than w, so that it
// is periodic to 1e-11. With rho = r^2/w^2: grad^2 z = (4/w^2)(rho - 1) z and
// grad^4 z = (16/w^4)(rho^2 - 4 rho + 2) z. With every site on one linear branch of stiffness c
// the model is B grad^4 z - E grad^2 z + c (z - s) = 0, so s = z + (B grad^4 z - E grad^2 z)/c
// makes z the exact solution; the discrete solution must approach it as a^2.
double manufactured_error(double a) {
  const double L = 20.0, h = 1.0, w = 2.0;
  const int n = static_cast<int>(std::lround(L / a));
  const Grid g = grid(n, a, true);
  Material m;
  m.bending = 1.0;
  m.tension = 2.0;
  m.contact_kappa = m.adhesion_k = 1.0;  // one stiffness on both branches: the problem is linear
  m.z_star = 1e9;
  std::vector<double> s(static_cast<std::size_t>(g.count())), exact(s.size());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double rho = (g.x(i) * g.x(i) + g.y(j) * g.y(j)) / (w * w);
      const double z = h * std::exp(-rho);
      const double lap = 4 / (w * w) * (rho - 1) * z;
      const double bilap = 16 / (w * w * w * w) * (rho * rho - 4 * rho + 2) * z;
      const auto k = static_cast<std::size_t>(j * n + i);
      exact[k] = z;
      s[k] = z + (m.bending * bilap - m.tension * lap) / m.contact_kappa;
    }
  scalar::SolveOptions opt;
  const scalar::Solution sol = scalar::solve(g, m, s, opt);
  EXPECT_TRUE(sol.converged);
  EXPECT_LT(sol.residual, 1e-8);
  double err = 0;
  for (std::size_t k = 0; k < s.size(); ++k) err = std::max(err, std::abs(sol.z[k] - exact[k]));
  return err;
}

TEST(ScalarModel, ManufacturedSolutionConvergesAtSecondOrder) {
  const double e1 = manufactured_error(0.5), e2 = manufactured_error(0.25),
               e3 = manufactured_error(0.125);
  // The error is not trivially small on the paper's 5 A lattice ...
  EXPECT_GT(e1, 1e-4);
  // ... and falls by 4 per halving of the spacing.
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1) << e2 << " " << e3;
}

// K is the Hessian of the discrete elastic energy: z^T K z / 2 equals the bending and tension
// sums evaluated directly, on open and periodic grids.
TEST(ScalarModel, MatrixIsTheHessianOfTheEnergy) {
  for (bool periodic : {false, true}) {
    const Grid g = grid(9, 0.5, periodic);
    Material m;
    m.bending = 1.3;
    m.tension = 7.0;
    const auto K = scalar::elastic_matrix(g, m.bending, m.tension);
    Random rng(periodic ? 3 : 4);
    Eigen::VectorXd z(g.count());
    std::vector<double> zs(static_cast<std::size_t>(g.count())), s(zs.size(), -10.0);
    for (int k = 0; k < g.count(); ++k) zs[static_cast<std::size_t>(k)] = z[k] = rng.uniform(-1, 1);
    const scalar::Energies e = scalar::energies(g, m, s, zs, 1e-9);
    EXPECT_NEAR(0.5 * z.dot(K * z), e.bending + e.tension, 1e-12 * (e.bending + e.tension));
    EXPECT_GT(e.bending, 0);
    EXPECT_GT(e.tension, 0);
    // symmetric
    const Eigen::SparseMatrix<double> Kt = K.transpose();
    EXPECT_NEAR((K - Kt).norm(), 0.0, 1e-12);
  }
}

// Free edges: a rigid translation or tilt of an open sheet costs no bending energy, and a
// translation no tension energy; on a periodic sheet a translation is free too.
TEST(ScalarModel, FreeEdgesCostNothingForRigidMotions) {
  const Grid g = grid(12, 0.5, false);
  const auto Kb = scalar::elastic_matrix(g, 1.0, 0.0);
  const auto Kt = scalar::elastic_matrix(g, 0.0, 1.0);
  Eigen::VectorXd tilt(g.count()), shift = Eigen::VectorXd::Constant(g.count(), 2.5);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) tilt[j * g.nx + i] = 0.3 * g.x(i) - 0.7 * g.y(j) + 1.0;
  EXPECT_LT((Kb * tilt).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((Kb * shift).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((Kt * shift).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((Kt * tilt).norm(), 1.0);  // tension resists a tilt (a stretched membrane)
  const auto Kp = scalar::elastic_matrix(grid(12, 0.5, true), 1.0, 1.0);
  EXPECT_LT((Kp * shift).cwiseAbs().maxCoeff(), 1e-12);
}

// An open sheet under a uniform load p on uniform springs c sinks uniformly to -p/c: with free
// edges there is no edge effect at all.
TEST(ScalarModel, UniformLoadOnFreeSheetSinksUniformly) {
  const Grid g = grid(15, 0.5, false);
  Material m;
  m.contact_kappa = 50.0;
  m.pressure = 0.2;
  const std::vector<double> s(static_cast<std::size_t>(g.count()), 0.0);
  const scalar::Solution sol = scalar::solve(g, m, s, scalar::SolveOptions{});
  EXPECT_TRUE(sol.converged);
  for (double z : sol.z) EXPECT_NEAR(z, -m.pressure / m.contact_kappa, 1e-12);
}

// Two 4 nm protrusions 24 nm apart. The tension is lowered to 20 eV/nm^2 so that the attached
// sheet's decay length sqrt(E/k) is 2 nm (the paper's E gives 20 nm, more than this sheet).
scenario::Scenario two_protrusions(double z_star, const char* boundary) {
  return scenario::parse_scenario(
      fmt::format("schema = 1\nname = \"t\"\n[sheet]\nsize_nm = [60.0, 40.0]\nboundary = \"{}\"\n"
                  "[[particles]]\ncenter_nm = [-12.0, 0.0]\ndiameter_nm = 4.0\n"
                  "[[particles]]\ncenter_nm = [12.0, 0.0]\ndiameter_nm = 4.0\n"
                  "[scalar]\nz_star_nm = {}\ntension = 20.0\n",
                  boundary, z_star),
      "two-protrusions");
}

// The attachment iteration on two protrusions: it terminates (converges, no cycle) well inside
// the bound, every site ends on the branch its d = z - s selects, the residual is at rounding
// level, and a second solve started from the result changes nothing (idempotent).
TEST(ScalarModel, AttachmentIterationTerminatesAndIsIdempotent) {
  for (const char* boundary : {"open", "periodic"}) {
    const scenario::Scenario sc = two_protrusions(0.5, boundary);
    const Grid g = scalar::grid_of(sc);
    const Material m = scalar::material_of(sc);
    const std::vector<double> s = scalar::substrate_height(sc, g);
    scalar::SolveOptions opt;
    const scalar::Solution a = scalar::solve(g, m, s, opt);
    ASSERT_TRUE(a.converged) << boundary;
    EXPECT_FALSE(a.cycled);
    EXPECT_GT(a.iterations, 2);  // the delaminated region really grew over several updates
    EXPECT_LT(a.iterations, 100);
    EXPECT_EQ(a.changes.back(), 0);
    EXPECT_GT(a.free_sites, 0);
    EXPECT_GT(a.contact_sites + a.adhered_sites, a.free_sites);
    EXPECT_LT(a.residual, 1e-6);
    for (std::size_t k = 0; k < s.size(); ++k)
      ASSERT_EQ(a.attachment[k], scalar::branch(a.z[k] - s[k], m, opt.contact_tolerance)) << k;
    // the sheet reaches the protrusion tops (4 nm) and does not sink into the substrate
    double zmax = 0, zmin = 0;
    for (double z : a.z) {
      zmax = std::max(zmax, z);
      zmin = std::min(zmin, z);
    }
    EXPECT_NEAR(zmax, 4.0, 0.05);
    EXPECT_GT(zmin, -0.05);

    const scalar::Solution b = scalar::solve(g, m, s, opt, a.attachment);
    EXPECT_TRUE(b.converged);
    EXPECT_EQ(b.iterations, 1);
    EXPECT_EQ(b.attachment, a.attachment);
    double dz = 0;
    for (std::size_t k = 0; k < s.size(); ++k) dz = std::max(dz, std::abs(a.z[k] - b.z[k]));
    EXPECT_LT(dz, 1e-12);
  }
}

// A solve continued from any on_progress state (what `delam scalar run --resume` reads back)
// ends exactly as the uninterrupted one: the same iterations, changes, branches and heights.
TEST(ScalarModel, SolveContinuedFromItsProgressEqualsTheUninterruptedSolve) {
  const scenario::Scenario sc = two_protrusions(0.5, "open");
  const Grid g = scalar::grid_of(sc);
  const Material m = scalar::material_of(sc);
  const std::vector<double> s = scalar::substrate_height(sc, g);
  std::vector<scalar::SolveProgress> states;
  scalar::SolveOptions opt;
  opt.on_progress = [&](const scalar::SolveProgress& p) { states.push_back(p); };
  const scalar::Solution whole = scalar::solve(g, m, s, opt);
  ASSERT_TRUE(whole.converged);
  ASSERT_GE(states.size(), 2u);
  // One state per solve that did not end the iteration.
  EXPECT_EQ(static_cast<std::int64_t>(states.size()), whole.iterations - 1);
  opt.on_progress = nullptr;
  for (const scalar::SolveProgress& p : states) {
    EXPECT_EQ(p.seen.size(), p.changes.size() + 1);
    const scalar::Solution rest = scalar::solve(g, m, s, opt, p);
    EXPECT_EQ(rest.iterations, whole.iterations) << p.iterations;
    EXPECT_EQ(rest.factorizations, whole.factorizations);
    EXPECT_EQ(rest.changes, whole.changes);
    EXPECT_EQ(rest.attachment, whole.attachment);
    EXPECT_EQ(rest.z, whole.z) << "bit for bit, from iteration " << p.iterations;
    EXPECT_EQ(rest.residual, whole.residual);
  }
  scalar::SolveProgress wrong = states.front();
  wrong.attachment.pop_back();
  EXPECT_THROW(scalar::solve(g, m, s, opt, wrong), Error);
}

// The paper's z* = 0 leaves the adhered branch empty: nothing holds the sheet down, and the
// iteration ends with the sheet lifted off everywhere, resting on the protrusion tops.
TEST(ScalarModel, PaperThresholdZeroLiftsTheWholeSheet) {
  const scenario::Scenario sc = two_protrusions(0.0, "open");
  const Grid g = scalar::grid_of(sc);
  const std::vector<double> s = scalar::substrate_height(sc, g);
  const scalar::Solution a = scalar::solve(g, scalar::material_of(sc), s, scalar::SolveOptions{});
  EXPECT_TRUE(a.converged);
  EXPECT_EQ(a.adhered_sites, 0);
  EXPECT_GT(a.free_sites, 0.99 * g.count());
  for (double z : a.z) EXPECT_GT(z, 3.5);
}

TEST(ScalarModel, SubstrateIsTheUpperHemisphere) {
  const scenario::Scenario sc = two_protrusions(0.5, "open");
  const Grid g = scalar::grid_of(sc);
  const std::vector<double> s = scalar::substrate_height(sc, g);
  ASSERT_EQ(g.nx, 120);
  ASSERT_EQ(g.ny, 80);
  double top = 0;
  int covered = 0;
  for (double v : s) {
    top = std::max(top, v);
    covered += v > 0;
  }
  EXPECT_NEAR(top, 4.0, 0.05);  // the sites nearest the centre (-12, 0) lie 0.35 nm off it
  // two discs of radius 2 nm: 2 pi 4 / 0.25 sites, within the discretisation
  EXPECT_NEAR(covered, 2 * M_PI * 4.0 / 0.25, 8);
}

// inputs/scalar-reference.toml lists every [scalar] key with its default: keep it true.
TEST(ScalarModel, RemainingIterationsExtrapolateTheDecayOfTheChanges) {
  using scalar::remaining_iterations;
  // Too little history, or changes not decreasing: unknown.
  EXPECT_FALSE(remaining_iterations({}, 100));
  EXPECT_FALSE(remaining_iterations({50}, 100));
  EXPECT_FALSE(remaining_iterations({10, 20}, 100));
  EXPECT_FALSE(remaining_iterations({10, 10}, 100));
  // The last solve changed nothing: the run is done.
  EXPECT_EQ(remaining_iterations({7, 0}, 100), 0);
  // 1000 -> 100 (r = 0.1): 10, then 1, then 0: three more solves.
  EXPECT_EQ(remaining_iterations({1000, 100}, 100), 3);
  // r = 1/2 from 64: 32, 16, 8, 4, 2, 1, 0: seven more; the geometric mean of the last two
  // ratios (1/2 and 1/2) is the same.
  EXPECT_EQ(remaining_iterations({256, 128, 64}, 100), 7);
  // Ratios 1/8 then 1/2: their geometric mean 1/4 from 64 gives 16, 4, 1, 0.
  EXPECT_EQ(remaining_iterations({1024, 128, 64}, 100), 4);
  // Capped by the iterations the run has left.
  EXPECT_EQ(remaining_iterations({256, 128, 64}, 5), 5);
}

TEST(ScalarScenario, ReferenceFileSpellsOutTheDefaults) {
  const std::string file = std::string(DELAM_SOURCE_DIR) + "/inputs/scalar-reference.toml";
  const auto doc = scenario::read_scenario(file);
  const scenario::ScalarParams def;
  const auto& a = doc.scalar;
  EXPECT_EQ(a.lattice_nm, def.lattice_nm);
  EXPECT_EQ(a.bending, def.bending);
  EXPECT_EQ(a.tension, def.tension);
  EXPECT_EQ(a.adhesion_k, def.adhesion_k);
  EXPECT_EQ(a.contact_kappa, def.contact_kappa);
  EXPECT_EQ(a.z_star_nm, def.z_star_nm);
  EXPECT_EQ(a.pressure, def.pressure);
  EXPECT_EQ(a.max_iterations, def.max_iterations);
  // the paper's values (Appendix B)
  EXPECT_EQ(def.lattice_nm, 0.5);
  EXPECT_EQ(def.bending, 1.0);
  EXPECT_EQ(def.tension, 2e3);
  EXPECT_EQ(def.adhesion_k, 5.0);
  EXPECT_EQ(def.contact_kappa, 1e4);
  EXPECT_EQ(def.z_star_nm, 0.0);
  // every key the reader knows is in the file
  const std::string text = read_text(file);
  for (const char* key : {"lattice_nm =", "bending =", "tension =", "adhesion_k =",
                          "contact_kappa =", "z_star_nm =", "pressure =", "max_iterations ="})
    EXPECT_NE(text.find(key), std::string::npos) << key;
}

TEST(ScalarScenario, UnknownAndBadKeysAreRefusedWithKeyAndLine) {
  const std::string head = "schema = 1\nname = \"t\"\n[sheet]\nsize_nm = [20.0, 20.0]\n[scalar]\n";
  try {
    scenario::parse_scenario(head + "kappa = 3.0\n", "bad.toml");
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scalar.kappa"), std::string::npos) << e.what();
  }
  for (const char* bad : {"contact_kappa = 0.0\n", "z_star_nm = -1.0\n", "lattice_nm = 0\n",
                          "max_iterations = 0\n", "bending = 0.0\ntension = 0.0\n"})
    EXPECT_THROW(scenario::parse_scenario(head + bad, "bad.toml"), InputError) << bad;
}

}  // namespace
}  // namespace delam::test
