// Energy terms: analytic values, F = -grad E by central differences, Newton's third law, rigid
// motion invariance, virial consistency, periodic seams.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "delam/coarse/model.hpp"
#include "delam/common/error.hpp"
#include "delam/scenario/scenario.hpp"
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
[[particles]]
center_nm = [-1.0, 0.5]
diameter_nm = 1.6
[[particles]]
center_nm = [1.2, -0.4]
diameter_nm = 1.2
[[nuclei]]
from_nm = [-2.0, 1.0]
to_nm = [0.5, 1.8]
width_nm = 0.8
force = 0.01
[coarse]
edge_band_nm = 1.0
bending_kernel = "{}"
)",
                                              layers, boundary, kernel),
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

double total_energy(const System& sys) {
  std::vector<Vec3> f(sys.state.x.size());
  EvalOptions opt;
  opt.damping = false;
  return evaluate_reference(sys, f, opt).energy.potential();
}

std::vector<Vec3> forces(const System& sys) {
  std::vector<Vec3> f(sys.state.x.size());
  EvalOptions opt;
  opt.damping = false;
  evaluate_reference(sys, f, opt);
  return f;
}

double& coord(Vec3& v, int d) { return d == 0 ? v.x : d == 1 ? v.y : v.z; }

/// Max relative error of F against -dE/dx by central differences (step h) over all coordinates.
/// Each particle's derivative uses only the bonds and quads that contain it (plus the external
/// terms), so that the difference is not lost in the round-off of the whole sheet's energy.
double finite_difference_error(const System& sys, double h = 1e-5) {
  const auto f = forces(sys);
  double worst = 0, scale = 0;
  for (const Vec3& fi : f)
    scale = std::max({scale, std::abs(fi.x), std::abs(fi.y), std::abs(fi.z)});
  for (std::size_t i = 0; i < sys.state.x.size(); ++i) {
    System local = sys;
    const int p = static_cast<int>(i);
    std::erase_if(local.topology.bonds, [&](const Bond& b) { return b.i != p && b.j != p; });
    std::erase_if(local.topology.quads,
                  [&](const Quad& q) { return q.i != p && q.j != p && q.k != p && q.l != p; });
    for (int d = 0; d < 3; ++d) {
      double& c = coord(local.state.x[i], d);
      const double c0 = c;
      c = c0 + h;
      const double ep = total_energy(local);
      c = c0 - h;
      const double em = total_energy(local);
      c = c0;
      const double fd = -(ep - em) / (2 * h);
      const double analytic = coord(const_cast<Vec3&>(f[i]), d);
      worst = std::max(worst, std::abs(fd - analytic) / std::max(std::abs(fd), 1e-3 * scale));
    }
  }
  return worst;
}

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

TEST(Terms, FlatSheetHasZeroBendingEnergy) {
  for (const char* kernel : {"lammps", "exact"}) {
    const auto s = small_scenario("open", 5, kernel);
    System sys = build_flat_sheet(s);
    std::vector<Vec3> f(sys.state.x.size());
    const double e = compute_impropers(sys.model.improper, sys.topology.quads, sys.model.box,
                                       sys.state.x, {f, {}, {}});
    EXPECT_LT(e, 1e-10) << kernel;
    double fmax = 0;
    for (const Vec3& fi : f) fmax = std::max(fmax, norm(fi));
    EXPECT_LT(fmax, 1e-5) << kernel;
  }
}

TEST(Terms, ForcesAreMinusTheEnergyGradient) {
  for (const char* boundary : {"open", "periodic"})
    for (int layers : {1, 5}) {
      System sys = rough_sheet(boundary, "exact", 3 + layers, layers);
      EXPECT_LT(finite_difference_error(sys), 1e-6) << boundary << " n=" << layers;
    }
}

TEST(Terms, LammpsKernelEqualsExactAwayFromTheClamp) {
  System a = rough_sheet("open", "lammps", 11), b = rough_sheet("open", "exact", 11);
  // No quad within the clamp's reach (|chi - pi| < 0.001) in this rough sheet:
  for (const Quad& q : a.topology.quads)
    ASSERT_GT(std::numbers::pi - improper_angle(a.model.improper, a.state.x[q.i], a.state.x[q.j],
                                                a.state.x[q.k], a.state.x[q.l]),
              0.0012);
  std::vector<Vec3> fa(a.state.x.size()), fb(b.state.x.size());
  const double ea =
      compute_impropers(a.model.improper, a.topology.quads, a.model.box, a.state.x, {fa, {}, {}});
  const double eb =
      compute_impropers(b.model.improper, b.topology.quads, b.model.box, b.state.x, {fb, {}, {}});
  EXPECT_NEAR(ea, eb, 1e-10 * eb);
  for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_LT(norm(fa[i] - fb[i]), 1e-9);
  EXPECT_LT(finite_difference_error(a), 1e-6);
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

TEST(Terms, InternalForcesObeyNewtonsThirdLawAndCarryNoTorque) {
  for (const char* kernel : {"lammps", "exact"}) {
    System sys = rough_sheet("open", kernel, 5);
    std::vector<Vec3> f(sys.state.x.size());
    const Accumulators acc{f, {}, {}};
    compute_bonds(sys.model.bond, sys.topology.bonds, sys.model.box, sys.state.x, acc);
    compute_impropers(sys.model.improper, sys.topology.quads, sys.model.box, sys.state.x, acc);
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

TEST(Terms, InternalEnergyIsInvariantUnderRigidMotion) {
  for (const char* kernel : {"lammps", "exact"}) {
    System sys = rough_sheet("open", kernel, 9);
    auto internal = [&](const std::vector<Vec3>& x) {
      std::vector<Vec3> f(x.size());
      return compute_bonds(sys.model.bond, sys.topology.bonds, sys.model.box, x, {f, {}, {}}) +
             compute_impropers(sys.model.improper, sys.topology.quads, sys.model.box, x,
                               {f, {}, {}});
    };
    const double e0 = internal(sys.state.x);
    // Rotation about an arbitrary axis (Rodrigues) plus a translation.
    const Vec3 axis = (1 / std::sqrt(1 + 4 + 9.0)) * Vec3{1, -2, 3};
    const double a = 0.7;
    std::vector<Vec3> moved;
    for (const Vec3& p : sys.state.x)
      moved.push_back(std::cos(a) * p + std::sin(a) * cross(axis, p) +
                      (1 - std::cos(a)) * dot(axis, p) * axis + Vec3{3.1, -7.2, 11.0});
    EXPECT_NEAR(internal(moved), e0, 1e-10 * e0) << kernel;
  }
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

TEST(Terms, PeriodicSheetTranslatedAcrossItsSeamKeepsItsEnergy) {
  System sys = rough_sheet("periodic", "lammps", 4);
  auto internal = [&](const std::vector<Vec3>& x) {
    std::vector<Vec3> f(x.size());
    return compute_bonds(sys.model.bond, sys.topology.bonds, sys.model.box, x, {f, {}, {}}) +
           compute_impropers(sys.model.improper, sys.topology.quads, sys.model.box, x, {f, {}, {}});
  };
  const double e0 = internal(sys.state.x);
  std::vector<Vec3> moved;
  for (const Vec3& p : sys.state.x)
    moved.push_back(
        sys.model.box.wrap(p + Vec3{0.37 * sys.model.box.lx(), 0.61 * sys.model.box.ly(), 0}));
  EXPECT_NEAR(internal(moved), e0, 1e-10 * e0);
  // The whole model too, with the spheres moved along.
  const double total0 = total_energy(sys);
  for (auto& s : sys.model.indenters)
    s.center = sys.model.box.wrap(s.center +
                                  Vec3{0.37 * sys.model.box.lx(), 0.61 * sys.model.box.ly(), 0});
  for (std::size_t i = 0; i < moved.size(); ++i) sys.state.x[i] = moved[i];
  EXPECT_NEAR(total_energy(sys), total0, 1e-9 * std::abs(total0));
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

}  // namespace
}  // namespace delam::coarse
