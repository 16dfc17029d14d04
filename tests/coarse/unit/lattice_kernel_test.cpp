// The fast lattice kernel against its oracle, evaluate_reference(), and its thread invariance.
#include "delam/coarse/lattice_kernel.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "delam/coarse/model.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::coarse {
namespace {

struct KernelCase {
  std::string name, boundary, kernel;
  int layers;
  double size_nm;
};
void PrintTo(const KernelCase& c, std::ostream* os) { *os << c.name; }

scenario::Scenario scenario_for(const KernelCase& c) {
  return scenario::parse_scenario(
      fmt::format(R"(schema = 1
name = "k"
[sheet]
size_nm = [{0}, {0}]
layers = {1}
boundary = "{2}"
[[particles]]
center_nm = [-1.5, 0.5]
diameter_nm = 2.0
[[particles]]
center_nm = [{3}, -0.4]
diameter_nm = 1.6
[[nuclei]]
from_nm = [-2.5, 1.5]
to_nm = [0.5, 2.5]
width_nm = 0.8
[coarse]
edge_band_nm = 1.0
bending_kernel = "{4}"
)",
                  c.size_nm, c.layers, c.boundary,
                  c.size_nm / 2 - (c.boundary == "periodic" ? 0.3 : 1.3), c.kernel),
      "k.toml");
}

class LatticeKernel : public ::testing::TestWithParam<KernelCase> {};

TEST_P(LatticeKernel, MatchesTheReferenceOnRoughSheets) {
  const KernelCase c = GetParam();
  const auto s = scenario_for(c);
  System sys = build_flat_sheet(s);
  test::perturb_into_contact(sys, 77, 0.4, 0.4, 0.0);
  sys.model = build_model(s, scenario::coarse_lattice(s), sys.state.x);

  std::vector<Vec3> ref(sys.state.x.size());
  EvalOptions opt;
  opt.damping = false;
  const Energies er = evaluate_reference(sys, ref, opt).energy;

  LatticeForces fast(scenario::coarse_lattice(s), sys.model, 1);
  const SoA x = to_soa(sys.state.x);
  SoA f;
  f.resize(x.size());
  const Energies ef = fast.compute(x, f);
  double fmax = 0, err = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    fmax = std::max({fmax, std::abs(ref[i].x), std::abs(ref[i].y), std::abs(ref[i].z)});
    err = std::max({err, std::abs(ref[i].x - f.x[i]), std::abs(ref[i].y - f.y[i]),
                    std::abs(ref[i].z - f.z[i])});
  }
  EXPECT_GT(fmax, 1.0);
  EXPECT_LT(err, 1e-12 * fmax) << err << " of " << fmax;
  auto rel = [](double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); };
  EXPECT_LT(rel(ef.bond, er.bond), 1e-12);
  EXPECT_LT(rel(ef.improper, er.improper), 1e-12);
  EXPECT_LT(rel(ef.wall, er.wall), 1e-12);
  EXPECT_LT(rel(ef.indent, er.indent), 1e-12);
  EXPECT_LT(rel(ef.adhesion, er.adhesion), 1e-12);
  EXPECT_LT(rel(ef.nuclei, er.nuclei), 1e-12);
  if (c.boundary == "open") {
    EXPECT_LT(rel(ef.edge_springs, er.edge_springs), 1e-12);
  }
}

TEST_P(LatticeKernel, IsBitwiseIndependentOfTheThreadCount) {
  const KernelCase c = GetParam();
  const auto s = scenario_for(c);
  System sys = build_flat_sheet(s);
  test::perturb_into_contact(sys, 78, 0.4, 0.4, 0.0);
  sys.model = build_model(s, scenario::coarse_lattice(s), sys.state.x);
  const SoA x = to_soa(sys.state.x);
  SoA f1, f2;
  f1.resize(x.size());
  f2.resize(x.size());
  LatticeForces one(scenario::coarse_lattice(s), sys.model, 1),
      two(scenario::coarse_lattice(s), sys.model, 2);
  const Energies e1 = one.compute(x, f1), e2 = two.compute(x, f2);
  EXPECT_EQ(f1.x, f2.x);
  EXPECT_EQ(f1.y, f2.y);
  EXPECT_EQ(f1.z, f2.z);
  EXPECT_EQ(e1.bond, e2.bond);
  EXPECT_EQ(e1.improper, e2.improper);
}

INSTANTIATE_TEST_SUITE_P(
    Sheets, LatticeKernel,
    ::testing::Values(KernelCase{"open_n1_lammps", "open", "lammps", 1, 7.0},
                      KernelCase{"open_n5_lammps", "open", "lammps", 5, 9.0},
                      KernelCase{"periodic_n1_lammps", "periodic", "lammps", 1, 7.0},
                      KernelCase{"periodic_n5_lammps", "periodic", "lammps", 5, 12.0},
                      KernelCase{"open_n1_exact", "open", "exact", 1, 7.0},
                      KernelCase{"periodic_n2_exact", "periodic", "exact", 2, 9.0}),
    [](const auto& p) { return p.param.name; });

}  // namespace
}  // namespace delam::coarse
