// Energy terms: analytic values, F = -grad E by central differences, Newton's third law, rigid
// motion invariance, virial consistency, periodic seams. The whole-sheet tests run on both force
// fields (TermsOnBothFields, below); the 2- and 4-particle geometries and the per-particle virial
// on the reference driver's per-term loops.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "delam/coarse/force_field.hpp"
#include "delam/coarse/model.hpp"
#include "delam/common/error.hpp"
#include "delam/scenario/scenario.hpp"
#include "fixtures.hpp"
#include "support.hpp"

namespace delam::coarse {
namespace {

using scenario::BendingKernel;

scenario::Scenario small_scenario(const std::string& boundary, int layers,
                                  const std::string& kernel) {
  return scenario::parse_scenario(fmt::format(R"(schema = 1
name = "unit"
[sheet]
size_nm = [5.0, 5.0]
layers = {}
boundary = "{}"
{}[coarse]
edge_band_nm = 1.0
bending_kernel = "{}"
)",
                                              layers, boundary, test::kParticlesAndNucleus, kernel),
                                  "unit.toml");
}

/// A rough sheet: in contact with wall and spheres, and no quad near flat (so both kernels are
/// smooth there).
System rough_sheet(const std::string& boundary, const std::string& kernel, std::uint64_t seed,
                   int layers = 1) {
  const auto s = small_scenario(boundary, layers, kernel);
  System sys = build_flat_sheet(s);
  test::perturb_into_contact(sys, seed, 0.4, 0.4, 0.0);
  sys.model = build_model(s, scenario::coarse_lattice(s), sys.state.x);
  return sys;
}

double& coord(Vec3& v, int d) { return d == 0 ? v.x : d == 1 ? v.y : v.z; }

TEST(Terms, BondAnalytic) {
  BondHarmonic p{20.0, 5.0};
  std::vector<Vec3> x{{0, 0, 0}, {3.0, 4.0, 1.2}}, f(2);
  const Bond b{0, 1};
  const double r = std::sqrt(9 + 16 + 1.44);
  const double e = compute_bonds(p, {&b, 1}, SimBox{}, x, {f, {}, {}});
  EXPECT_NEAR(e, 20.0 * (r - 5) * (r - 5), 1e-12);
  const double fmag = 2 * 20.0 * (r - 5);  // attractive (r > r0): pulls 1 toward 0
  EXPECT_NEAR(f[1].x, -fmag * 3.0 / r, 1e-12);
  EXPECT_NEAR(f[0].z, fmag * 1.2 / r, 1e-12);
}

TEST(Terms, ImproperAnalyticFold) {
  // J-K along x; I in the plane at +y; L folded out of the plane by theta around J-K.
  const double theta = 0.3, h = 5 * std::sqrt(3.0) / 2;
  const Vec3 xi{2.5, h, 0}, xj{0, 0, 0}, xk{5, 0, 0},
      xl{2.5, -h * std::cos(theta), h * std::sin(theta)};
  for (auto kernel : {BendingKernel::lammps, BendingKernel::exact}) {
    ImproperHarmonic p{2.0, std::numbers::pi, kernel};
    std::vector<Vec3> x{xi, xj, xk, xl}, f(4);
    const Quad q{0, 1, 2, 3};
    EXPECT_NEAR(improper_angle(p, xi, xj, xk, xl), std::numbers::pi - theta, 1e-12);
    const double e = compute_impropers(p, {&q, 1}, SimBox{}, x, {f, {}, {}});
    EXPECT_NEAR(e, 2.0 * theta * theta, 1e-12);
    Vec3 sum;
    for (const Vec3& fi : f) sum += fi;
    EXPECT_NEAR(norm(sum), 0, 1e-12);
    EXPECT_LT(f[3].z, 0);  // pushes L back toward flat
  }
}

TEST(Terms, LammpsKernelIsClampedNearFlat) {
  // |chi - pi| = 1e-4 rad: LAMMPS divides by max(sin chi, 0.001), so its force is 10x weaker
  // than -grad E; the exact kernel is not.
  const double theta = 1e-4, h = 5 * std::sqrt(3.0) / 2;
  std::vector<Vec3> x{
      {2.5, h, 0}, {0, 0, 0}, {5, 0, 0}, {2.5, -h * std::cos(theta), h * std::sin(theta)}};
  const Quad q{0, 1, 2, 3};
  std::vector<Vec3> fl(4), fe(4);
  compute_impropers({1.0, std::numbers::pi, BendingKernel::lammps}, {&q, 1}, SimBox{}, x,
                    {fl, {}, {}});
  compute_impropers({1.0, std::numbers::pi, BendingKernel::exact}, {&q, 1}, SimBox{}, x,
                    {fe, {}, {}});
  EXPECT_NEAR(fl[3].z / fe[3].z, std::sin(theta) / 0.001, 1e-3);
}

TEST(Terms, PerAtomVirialSumsToTheSystemVirial) {
  System sys = rough_sheet("open", "lammps", 21);
  std::vector<Vec3> f(sys.state.x.size());
  std::vector<Virial> w(sys.state.x.size(), Virial{});
  const Accumulators acc{f, w, {}};
  compute_bonds(sys.model.bond, sys.topology.bonds, sys.model.box, sys.state.x, acc);
  compute_impropers(sys.model.improper, sys.topology.quads, sys.model.box, sys.state.x, acc);
  // Open sheet, internal forces: W = sum_i x_i (x) F_i.
  Virial expect{}, got{};
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Vec3& x = sys.state.x[i];
    const Virial xi{x.x * f[i].x, x.y * f[i].y, x.z * f[i].z,
                    x.x * f[i].y, x.x * f[i].z, x.y * f[i].z};
    for (int c = 0; c < 6; ++c) {
      expect[c] += xi[c];
      got[c] += w[i][c];
    }
  }
  for (int c = 0; c < 6; ++c)
    EXPECT_NEAR(got[c], expect[c], 1e-9 * std::max(1.0, std::abs(expect[c])));
}

TEST(Terms, ExternalTermsAnalytic) {
  std::vector<Vec3> x{{0, 0, 0.4}}, f(1);
  EXPECT_NEAR(compute_wall({1.5, 1.0}, x, f), 1.5 * 0.36, 1e-14);
  EXPECT_NEAR(f[0].z, 2 * 1.5 * 0.6, 1e-14);
  x[0].z = 0;
  EXPECT_THROW(compute_wall({1.5, 1.0}, x, f), Error);

  // Sphere of radius 10 centred at z = 10; particle 1 A inside.
  SphereIndenter s{{1, 2, 10}, 10, 0.5};
  x = {{1 + 9 * 0.6, 2 + 9 * 0.8, 10}};
  f = {Vec3{}};
  EXPECT_NEAR(compute_indenters({&s, 1}, SimBox{}, x, f), 0.5 / 3, 1e-13);
  EXPECT_NEAR(f[0].x, 0.5 * 0.6, 1e-13);
  EXPECT_NEAR(f[0].y, 0.5 * 0.8, 1e-13);

  EdgeSprings sp{0.2, {0}, {{1, 1, 5}}};
  x = {{2, 3, 9}};
  f = {Vec3{}};
  EXPECT_NEAR(compute_edge_springs(sp, x, f), 0.1 * (1 + 4), 1e-14);
  EXPECT_NEAR(f[0].y, -0.4, 1e-14);
  EXPECT_EQ(f[0].z, 0);

  ConstantForce c{{0, 0, 0.01}, {0}};
  x = {{2, 3, 9}};
  f = {Vec3{}};
  EXPECT_NEAR(compute_constant_force(c, x, f), -0.09, 1e-15);
  EXPECT_EQ(f[0].z, 0.01);

  Adhesion adhesion;  // the paper's: constant F_z = -0.001 eV/A on every particle
  adhesion.constant.force_z = -0.001;
  f = {Vec3{}};
  EXPECT_NEAR(compute_adhesion(adhesion, x, f), 0.009, 1e-15);
  EXPECT_EQ(f[0].z, -0.001);
}

TEST(Terms, StressConversionFollowsThePaper) {
  System sys = rough_sheet("open", "lammps", 2, 2);
  // V = 12.5 A^2 x 3 A x n, 1 bar = 1e-4 GPa.
  EXPECT_NEAR(stress_to_GPa(sys.model, 1e6), 1e6 * 1e-4 / (12.5 * 3 * 2), 1e-9);
}

// ---- The same term tests on both force fields (OpenMM's pattern) ----
// Each body below runs on the reference driver and on the lattice kernel through the one
// ForceField interface (make_force_field), so the two cannot drift apart without a test failing.
// The per-particle virial and the hand-built 2- and 4-particle geometries above need the reference
// driver's per-interaction entry points; the lattice kernel only evaluates whole sheets.

enum class Field { reference, lattice };
const char* name_of(Field f) { return f == Field::reference ? "reference" : "lattice"; }
void PrintTo(Field f, std::ostream* os) { *os << name_of(f); }
std::string field_name(const ::testing::TestParamInfo<Field>& p) { return name_of(p.param); }

/// The force field of kind `field` for `sys` (the reference driver: the same particles with the
/// index-list topology, which make_force_field picks for a system without a lattice). Build it
/// after the last change to sys.model: the lattice kernel keeps a copy.
std::unique_ptr<ForceField> field_for(System& sys, Field field) {
  if (field == Field::reference) sys.lattice.reset();
  return make_force_field(sys, 1);
}

/// Only the bonds and impropers act: the external terms switched off (the wall's refusal of a
/// particle at or below z = 0 stays, whatever its stiffness).
void internal_terms_only(Model& m) {
  m.wall.epsilon = 0;
  m.indenters.clear();
  m.adhesion = Adhesion{};
  m.edge = EdgeSprings{};
  m.nuclei.clear();
}

struct FieldForces {
  Energies energy;
  std::vector<Vec3> f;
};
FieldForces compute(ForceField& ff, std::span<const Vec3> x) {
  const SoA xs = to_soa(x);
  SoA fs;
  fs.resize(xs.size());
  FieldForces out;
  out.energy = ff.compute(xs, fs);
  out.f.resize(x.size());
  from_soa(fs, out.f);
  return out;
}

/// Max relative error of F against -dE/dx over all coordinates, dE/dx by the fourth-order central
/// difference (E(x-2h) - 8 E(x-h) + 8 E(x+h) - E(x+2h)) / 12h of the whole sheet's energy. The
/// lattice kernel has no per-particle topology to trim, so the round-off of the whole energy
/// (~1e-16 E / h) limits h: at h = 4e-4 A the worst errors here are 1.3e-8 to 3.4e-8 (the
/// second-order difference of the trimmed per-particle energy at 1e-5 A gave 1.6e-8 to 2.3e-8; of
/// the whole energy, up to 9.9e-7).
double finite_difference_error(ForceField& ff, std::span<const Vec3> x0, double h = 4e-4) {
  const auto f = compute(ff, x0).f;
  double worst = 0, scale = 0;
  for (const Vec3& fi : f)
    scale = std::max({scale, std::abs(fi.x), std::abs(fi.y), std::abs(fi.z)});
  std::vector<Vec3> x(x0.begin(), x0.end());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      double& c = coord(x[i], d);
      const double c0 = c;
      auto energy_at = [&](double offset) {
        c = c0 + offset;
        return compute(ff, x).energy.potential();
      };
      const double dedx =
          (energy_at(-2 * h) - 8 * energy_at(-h) + 8 * energy_at(h) - energy_at(2 * h)) / (12 * h);
      c = c0;
      const double fd = -dedx;
      const double analytic = coord(const_cast<Vec3&>(f[i]), d);
      worst = std::max(worst, std::abs(fd - analytic) / std::max(std::abs(fd), 1e-3 * scale));
    }
  return worst;
}

class TermsOnBothFields : public ::testing::TestWithParam<Field> {};

TEST_P(TermsOnBothFields, ForcesAreMinusTheEnergyGradient) {
  for (const char* boundary : {"open", "periodic"})
    for (int layers : {1, 5}) {
      System sys = rough_sheet(boundary, "exact", 3 + layers, layers);
      auto ff = field_for(sys, GetParam());
      EXPECT_LT(finite_difference_error(*ff, sys.state.x), 1e-6) << boundary << " n=" << layers;
    }
}

TEST_P(TermsOnBothFields, FlatSheetHasZeroBendingEnergy) {
  for (const char* kernel : {"lammps", "exact"}) {
    const auto s = small_scenario("open", 5, kernel);
    System sys = build_flat_sheet(s);
    internal_terms_only(sys.model);
    auto ff = field_for(sys, GetParam());
    const FieldForces r = compute(*ff, sys.state.x);
    EXPECT_LT(r.energy.improper, 1e-10) << kernel;
    double fmax = 0;
    for (const Vec3& fi : r.f) fmax = std::max(fmax, norm(fi));
    EXPECT_LT(fmax, 1e-5) << kernel;  // bonds at rest too: the flat sheet is the ground state
  }
}

TEST_P(TermsOnBothFields, LammpsKernelEqualsExactAwayFromTheClamp) {
  System a = rough_sheet("open", "lammps", 11), b = rough_sheet("open", "exact", 11);
  // No quad within the clamp's reach (|chi - pi| < 0.001) in this rough sheet:
  for (const Quad& q : a.topology.quads)
    ASSERT_GT(std::numbers::pi - improper_angle(a.model.improper, a.state.x[q.i], a.state.x[q.j],
                                                a.state.x[q.k], a.state.x[q.l]),
              0.0012);
  auto fa_all = field_for(a, GetParam());
  EXPECT_LT(finite_difference_error(*fa_all, a.state.x), 1e-6);
  // The improper term alone: the other terms are the same in both.
  internal_terms_only(a.model);
  internal_terms_only(b.model);
  a.model.bond.k = 0;
  b.model.bond.k = 0;
  auto ffa = field_for(a, GetParam()), ffb = field_for(b, GetParam());
  const FieldForces ra = compute(*ffa, a.state.x), rb = compute(*ffb, b.state.x);
  EXPECT_NEAR(ra.energy.improper, rb.energy.improper, 1e-10 * rb.energy.improper);
  for (std::size_t i = 0; i < ra.f.size(); ++i) EXPECT_LT(norm(ra.f[i] - rb.f[i]), 1e-9);
}

TEST_P(TermsOnBothFields, InternalForcesObeyNewtonsThirdLawAndCarryNoTorque) {
  for (const char* kernel : {"lammps", "exact"}) {
    System sys = rough_sheet("open", kernel, 5);
    internal_terms_only(sys.model);
    auto ff = field_for(sys, GetParam());
    const auto f = compute(*ff, sys.state.x).f;
    Vec3 sum, torque;
    double scale = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      sum += f[i];
      torque += cross(sys.state.x[i], f[i]);
      scale = std::max(scale, norm(f[i]));
    }
    EXPECT_LT(norm(sum), 1e-10 * scale) << kernel;
    EXPECT_LT(norm(torque), 1e-9 * scale * 30) << kernel;
  }
}

TEST_P(TermsOnBothFields, InternalEnergyIsInvariantUnderRigidMotion) {
  for (const char* kernel : {"lammps", "exact"}) {
    System sys = rough_sheet("open", kernel, 9);
    internal_terms_only(sys.model);
    auto ff = field_for(sys, GetParam());
    auto internal = [&](const std::vector<Vec3>& x) {
      const Energies e = compute(*ff, x).energy;
      return e.bond + e.improper;
    };
    const double e0 = internal(sys.state.x);
    // Rotation about an arbitrary axis (Rodrigues) plus a translation, lifted as a whole so that
    // no particle ends at or below the substrate plane (which both force fields refuse).
    const Vec3 axis = (1 / std::sqrt(1 + 4 + 9.0)) * Vec3{1, -2, 3};
    const double a = 0.7;
    std::vector<Vec3> moved;
    double zmin = 0;
    for (const Vec3& p : sys.state.x) {
      moved.push_back(std::cos(a) * p + std::sin(a) * cross(axis, p) +
                      (1 - std::cos(a)) * dot(axis, p) * axis + Vec3{3.1, -7.2, 11.0});
      zmin = std::min(zmin, moved.back().z);
    }
    for (Vec3& p : moved) p.z += 1.0 - zmin;
    EXPECT_NEAR(internal(moved), e0, 1e-10 * e0) << kernel;
  }
}

TEST_P(TermsOnBothFields, PeriodicSheetTranslatedAcrossItsSeamKeepsItsEnergy) {
  System sys = rough_sheet("periodic", "lammps", 4);
  const Vec3 shift{0.37 * sys.model.box.lx(), 0.61 * sys.model.box.ly(), 0};
  std::vector<Vec3> moved;
  for (const Vec3& p : sys.state.x) moved.push_back(sys.model.box.wrap(p + shift));
  {
    System internal_only = sys;
    internal_terms_only(internal_only.model);
    auto ff = field_for(internal_only, GetParam());
    auto internal = [&](const std::vector<Vec3>& x) {
      const Energies e = compute(*ff, x).energy;
      return e.bond + e.improper;
    };
    const double e0 = internal(sys.state.x);
    EXPECT_NEAR(internal(moved), e0, 1e-10 * e0);
  }
  // The whole model too, with the spheres moved along.
  auto ff0 = field_for(sys, GetParam());
  const double total0 = compute(*ff0, sys.state.x).energy.potential();
  System shifted = sys;
  for (auto& s : shifted.model.indenters) s.center = shifted.model.box.wrap(s.center + shift);
  shifted.state.x = moved;
  auto ff1 = field_for(shifted, GetParam());
  EXPECT_NEAR(compute(*ff1, shifted.state.x).energy.potential(), total0, 1e-9 * std::abs(total0));
}

/// A flat sheet whose bonds all sit at the lattice spacing a with the rest length set to
/// a / (1 + s): every bond stretched by the same dr = a - r0, every quad flat, so
/// E_bond = n_bonds K dr^2 (LAMMPS' bond_style harmonic: no factor 1/2) and E_improper = 0.
TEST_P(TermsOnBothFields, UniformlyStretchedFlatSheetHasTheAnalyticBondEnergy) {
  for (const char* boundary : {"open", "periodic"}) {
    const auto s = small_scenario(boundary, 2, "exact");
    System sys = build_flat_sheet(s);
    internal_terms_only(sys.model);
    const double a = sys.lattice->a;
    sys.model.bond.r0 = a / 1.01;
    auto ff = field_for(sys, GetParam());
    const Energies e = compute(*ff, sys.state.x).energy;
    const double dr = a - sys.model.bond.r0;
    const double expect =
        static_cast<double>(sys.topology.bonds.size()) * sys.model.bond.k * dr * dr;
    EXPECT_GT(expect, 0.0);
    EXPECT_NEAR(e.bond, expect, 1e-9 * expect) << boundary;
    EXPECT_LT(e.improper, 1e-12 * expect) << boundary;
  }
}

INSTANTIATE_TEST_SUITE_P(ReferenceAndLattice, TermsOnBothFields,
                         ::testing::Values(Field::reference, Field::lattice), field_name);

}  // namespace
}  // namespace delam::coarse
