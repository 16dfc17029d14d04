// The term tests over both force fields from one test body (OpenMM's pattern): every case runs
// on the reference driver and on the lattice kernel, which call the same evaluators. Analytic
// energies of each term, F = -grad E by central differences, and the lj adhesion's evaluator.
#include "delam/coarse/force_field.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "delam/coarse/model.hpp"
#include "delam/coarse/terms/adhesion_lj.hpp"
#include "delam/scenario/scenario.hpp"
#include "fixtures.hpp"
#include "support.hpp"

namespace delam::coarse {
namespace {

enum class Field { reference, lattice };

struct FieldCase {
  std::string name;
  Field field;
  std::string boundary, bending, adhesion;
};
void PrintTo(const FieldCase& c, std::ostream* os) { *os << c.name; }

scenario::Scenario scenario_for(const FieldCase& c, bool particles = true) {
  std::string text = fmt::format(R"(schema = 1
name = "ff"
[sheet]
size_nm = [5.0, 5.0]
layers = 2
boundary = "{}"
)",
                                 c.boundary);
  if (particles) text += test::kParticlesAndNucleus;
  text += fmt::format(R"([coarse]
edge_band_nm = 1.0
bending_kernel = "{}"
adhesion = "{}"
)",
                      c.bending, c.adhesion);
  if (c.adhesion == "lj") text += "adhesion_lj_sigma = 1.5\nadhesion_lj_cutoff = 8.0\n";
  return scenario::parse_scenario(text, "ff.toml");
}

/// The system with the case's force field: the reference driver is what make_force_field picks
/// for a system without a lattice (same particles, index-list topology).
std::unique_ptr<ForceField> field_for(System& sys, Field field) {
  if (field == Field::reference) sys.lattice.reset();
  return make_force_field(sys, 1);
}

class ForceFields : public ::testing::TestWithParam<FieldCase> {};

void flat_sheet_case(const FieldCase& c);

TEST_P(ForceFields, FlatSheetHasTheAnalyticPlaneEnergies) {
  for (const char* bending : {"lammps", "exact"}) {
    FieldCase c = GetParam();
    c.bending = bending;
    SCOPED_TRACE(bending);
    flat_sheet_case(c);
  }
}

void flat_sheet_case(const FieldCase& c) {
  const auto s = scenario_for(c, false);
  System sys = build_flat_sheet(s);
  const double z0 = 0.7;  // inside the substrate wall's range (r_c = 1 A)
  for (Vec3& p : sys.state.x) p.z = z0;
  auto ff = field_for(sys, c.field);
  const SoA x = to_soa(sys.state.x);
  SoA f;
  f.resize(x.size());
  const Energies e = ff->compute(x, f);
  const double n = static_cast<double>(x.size());
  const auto& cp = s.coarse;
  EXPECT_NEAR(e.bond, 0, 1e-12);
  EXPECT_NEAR(e.improper, 0, 1e-10);
  EXPECT_NEAR(e.wall, n * cp.wall_epsilon * (cp.wall_cutoff - z0) * (cp.wall_cutoff - z0), 1e-10);
  double e_adhesion = cp.adhesion_force * z0, f_adhesion = -cp.adhesion_force;
  if (c.adhesion == "lj") {
    const double sr6 = std::pow(cp.adhesion_lj_sigma / z0, 6);
    const double src6 = std::pow(cp.adhesion_lj_sigma / cp.adhesion_lj_cutoff, 6);
    const double eps = cp.adhesion_lj_epsilon;
    e_adhesion = 4 * eps * (sr6 * sr6 - sr6) - 4 * eps * (src6 * src6 - src6);
    f_adhesion = 24 * eps * (2 * sr6 * sr6 - sr6) / z0;
  }
  EXPECT_NEAR(e.adhesion, n * e_adhesion, 1e-9 * std::abs(n * e_adhesion));
  const double fz = 2 * cp.wall_epsilon * (cp.wall_cutoff - z0) + f_adhesion;
  // Interior particles: no in-plane force, the plane terms only (edges: edge springs at rest).
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(f.z[i], fz, 1e-9 * std::abs(fz)) << i;
    EXPECT_NEAR(f.x[i], 0, 1e-9) << i;
  }
}

TEST_P(ForceFields, ForcesAreMinusTheEnergyGradient) {
  const FieldCase c = GetParam();
  const auto s = scenario_for(c);
  System sys = build_flat_sheet(s);
  test::perturb_into_contact(sys, 11, 0.4, 0.4, 0.0);
  sys.model = build_model(s, scenario::coarse_lattice(s), sys.state.x);
  if (c.adhesion == "lj") {
    // Inside the lj wall's reach but off its hard core (the harmonic wall still touches).
    for (Vec3& p : sys.state.x) p.z += 1.5;
  }
  auto ff = field_for(sys, c.field);
  SoA x = to_soa(sys.state.x), f, scratch;
  f.resize(x.size());
  scratch.resize(x.size());
  ff->compute(x, f);
  double scale = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    scale = std::max({scale, std::abs(f.x[i]), std::abs(f.y[i]), std::abs(f.z[i])});
  auto energy = [&] { return ff->compute(x, scratch).potential(); };
  // 60 random coordinates; the whole sheet's energy (~100 particles) keeps round-off small.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, 3 * x.size() - 1);
  const double h = 1e-5;
  double worst = 0;
  for (int k = 0; k < 60; ++k) {
    const std::size_t q = pick(rng), i = q / 3;
    std::vector<double>& comp = q % 3 == 0 ? x.x : q % 3 == 1 ? x.y : x.z;
    const double analytic = (q % 3 == 0 ? f.x : q % 3 == 1 ? f.y : f.z)[i];
    const double c0 = comp[i];
    comp[i] = c0 + h;
    const double ep = energy();
    comp[i] = c0 - h;
    const double em = energy();
    comp[i] = c0;
    const double fd = -(ep - em) / (2 * h);
    worst = std::max(worst, std::abs(fd - analytic) / std::max(std::abs(fd), 1e-2 * scale));
  }
  EXPECT_LT(worst, 1e-5);
}

// F = -grad E needs the exact bending kernel (LAMMPS' clamps sin chi within 1 mrad of flat); the
// lammps kernel runs in the flat-sheet cases, where the clamp does not matter.
INSTANTIATE_TEST_SUITE_P(
    BothKernels, ForceFields,
    ::testing::Values(
        FieldCase{"reference_open_exact", Field::reference, "open", "exact", "constant"},
        FieldCase{"lattice_open_exact", Field::lattice, "open", "exact", "constant"},
        FieldCase{"reference_periodic_exact", Field::reference, "periodic", "exact", "constant"},
        FieldCase{"lattice_periodic_exact", Field::lattice, "periodic", "exact", "constant"},
        FieldCase{"reference_open_lj", Field::reference, "open", "exact", "lj"},
        FieldCase{"lattice_open_lj", Field::lattice, "open", "exact", "lj"},
        FieldCase{"reference_periodic_lj", Field::reference, "periodic", "exact", "lj"},
        FieldCase{"lattice_periodic_lj", Field::lattice, "periodic", "exact", "lj"}),
    [](const auto& p) { return p.param.name; });

TEST(AdhesionLj, MinimumAtTwoToTheSixthSigmaAndZeroAtTheCutoff) {
  const LjWall126 w = LjWall126::make(0.34, 1.0, 25.0);
  const double zmin = std::pow(2.0, 1.0 / 6.0);
  const PlaneForce at_min = evaluate(w, zmin);
  EXPECT_NEAR(at_min.fz, 0, 1e-14);
  EXPECT_NEAR(at_min.energy, -0.34 - w.offset, 1e-14);  // well depth eps, shifted
  EXPECT_GT(evaluate(w, 0.99 * zmin).fz, 0);            // repulsive inside
  EXPECT_LT(evaluate(w, 1.01 * zmin).fz, 0);            // attractive outside
  EXPECT_NEAR(evaluate(w, 25.0 - 1e-12).energy, 0, 1e-15);
  EXPECT_EQ(evaluate(w, 25.0).energy, 0);
  EXPECT_EQ(evaluate(w, 30.0).fz, 0);
}

TEST(AdhesionLj, ForceIsMinusTheEnergyDerivative) {
  const LjWall126 w = LjWall126::make(0.5, 2.0, 9.0);
  for (double z = 1.6; z < 8.9; z += 0.173) {
    const double h = 1e-6 * z;
    const double fd = -(evaluate(w, z + h).energy - evaluate(w, z - h).energy) / (2 * h);
    const double f = evaluate(w, z).fz;
    EXPECT_NEAR(f, fd, 1e-7 * std::max(1.0, std::abs(f))) << z;
  }
}

}  // namespace
}  // namespace delam::coarse
