// delam properties, xval (the real lmp): the CG experiments natively and on the exported deck;
// AIREBO elastic constants against the same computation done by hand in a LAMMPS input written
// here; model A's adhesion curve from the deck's fix wall against its closed form.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "delam/atomistic/commands.hpp"
#include "delam/properties/analysis.hpp"
#include "delam/properties/experiments.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::properties {
namespace {

scenario::Scenario builtin() {
  return scenario::parse_scenario(scenario::builtin_two_particles_toml(), "<built-in>");
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(PropertiesXval, CoarseDeckInLammpsAgreesWithNativeTo1e6) {
  test::TempDir dir("delam-properties-xval");
  auto s = builtin();
  s.sheet.layers = 2;
  s.coarse.lattice = 4.5;
  s.coarse.k_stretch = 11.0;
  s.coarse.k_bend = 0.8;
  ExperimentOptions o;
  o.lmp = test::lammps_executable();
  o.coarse_cell = 8;
  o.coarse_tubes = {40, 56, 80};
  const auto native = coarse_elastic(s, o);
  const auto deck = coarse_lammps_elastic(s, o, dir / "elastic");
  EXPECT_LT(rel(deck.constants.c11, native.constants.c11), 1e-6);
  EXPECT_LT(rel(deck.constants.c22, native.constants.c22), 1e-6);
  EXPECT_LT(rel(deck.constants.c12, native.constants.c12), 1e-6);
  const auto bn = coarse_bending(s, o);
  const auto bd = coarse_lammps_bending(s, o, dir / "bending");
  ASSERT_EQ(bn.points.size(), bd.points.size());
  for (std::size_t k = 0; k < bn.points.size(); ++k) {
    EXPECT_LT(rel(bd.points[k].energy_per_area, bn.points[k].energy_per_area), 1e-6) << k;
    EXPECT_LT(rel(bd.points[k].radius, bn.points[k].radius), 1e-6) << k;
  }
  EXPECT_LT(rel(bd.fit.kappa, bn.fit.kappa), 1e-6);
}

/// The hand computation: graphene from LAMMPS' own lattice command (not delam's data file), the
/// box relaxed, the strained states minimised, C11, C22, C12 from the energies below.
TEST(PropertiesXval, AireboElasticConstantsAgreeWithAHandWrittenLammpsInput) {
  test::TempDir dir("delam-properties-airebo");
  const auto s = builtin();
  const double d = s.atomistic.bond_length, ax = 3 * d, ay = std::sqrt(3.0) * d, step = 1e-3;
  const std::string pot = (atomistic::potential_directory({}) / "CH.airebo").string();
  std::string in = fmt::format(
      "units metal\natom_style atomic\nboundary p p m\n"
      "lattice custom 1.0 a1 {ax} 0 0 a2 0 {ay} 0 a3 0 0 10 basis 0 0 0 basis {b1} 0 0 "
      "basis 0.5 0.5 0 basis {b3} 0.5 0\n"
      "region cell block 0 3 0 5 -0.5 0.5\ncreate_box 1 cell\ncreate_atoms 1 box\n"
      "mass 1 12.011\n",
      fmt::arg("ax", ax), fmt::arg("ay", ay), fmt::arg("b1", 1.0 / 3), fmt::arg("b3", 5.0 / 6));
  const std::string pair = fmt::format(
      "pair_style airebo 3.0 1 1\npair_coeff * * {} C\nthermo_modify norm no\nmin_style cg\n", pot);
  in += pair;
  in +=
      "fix r all box/relax x 0.0 y 0.0 couple none vmax 0.001\nminimize 0 1e-10 10000 100000\n"
      "unfix r\nfix r all box/relax x 0.0 y 0.0 couple none vmax 0.001\n"
      "minimize 0 1e-10 10000 100000\nunfix r\nminimize 0 1e-10 10000 100000\n"
      "print \"hand-area $(lx*ly:%.17g)\"\nwrite_data ref.data\n";
  const double tx[4] = {step, step, -step, -step}, ty[4] = {step, -step, step, -step};
  auto state = [&](const std::string& tag, double ex, double ey) {
    in += "clear\nunits metal\natom_style atomic\nboundary p p m\nread_data ref.data\n" + pair;
    in += fmt::format("change_box all x scale {:.17g} y scale {:.17g} remap\n", 1 + ex, 1 + ey);
    in += fmt::format("minimize 0 1e-10 10000 100000\nprint \"{} $(pe:%.17g)\"\n", tag);
  };
  state("hand-0", 0, 0);
  state("hand-xp", step, 0);
  state("hand-xm", -step, 0);
  state("hand-yp", 0, step);
  state("hand-ym", 0, -step);
  for (int k = 0; k < 4; ++k) state(fmt::format("hand-m{}", k), tx[k], ty[k]);
  test::write_text(dir / "in.hand.lmp", in);
  const auto out = test::run_lammps(dir.path(), "in.hand.lmp").output;
  auto e = [&](const std::string& tag) { return test::tagged_values(out, tag).at(0); };
  const double area = e("hand-area"), e0 = e("hand-0");
  const double sxx = (e("hand-xp") - e("hand-xm")) / (2 * step * area);
  const double syy = (e("hand-yp") - e("hand-ym")) / (2 * step * area);
  const double c11 = (e("hand-xp") - 2 * e0 + e("hand-xm")) / (step * step * area) - sxx;
  const double c22 = (e("hand-yp") - 2 * e0 + e("hand-ym")) / (step * step * area) - syy;
  const double c12 =
      (e("hand-m0") - e("hand-m1") - e("hand-m2") + e("hand-m3")) / (4 * step * step * area);

  ExperimentOptions o;
  o.lmp = test::lammps_executable();
  o.strain = step;
  AireboReference ref;
  const auto ex = airebo_elastic(s, o, {3, 5}, dir / "delam", &ref);
  EXPECT_LT(rel(ex.constants.c11, c11), 1e-4) << ex.constants.c11 << " vs " << c11;
  EXPECT_LT(rel(ex.constants.c22, c22), 1e-4) << ex.constants.c22 << " vs " << c22;
  EXPECT_LT(rel(ex.constants.c12, c12), 1e-4) << ex.constants.c12 << " vs " << c12;
  // and AIREBO graphene is elastically isotropic (hexagonal): C11 = C22 at small strain
  EXPECT_LT(rel(ex.constants.c11, ex.constants.c22), 1e-3);
}

TEST(PropertiesXval, ModelADeckWallEqualsTheClosedFormAndItsForceIsMinusTheSlope) {
  test::TempDir dir("delam-properties-wall");
  const auto s = builtin();
  ExperimentOptions o;
  o.lmp = test::lammps_executable();
  std::vector<double> h;
  for (double x = 0.9; x < 4; x += (x < 1.3 ? 0.002 : 0.05)) h.push_back(x);
  h.push_back(26);
  h.push_back(27);
  const auto ex = model_a_adhesion(s, o, h, dir / "a");
  const auto& lj = s.atomistic.lj;
  const double rho = graphene_density(s);
  ASSERT_TRUE(ex.analysis.finite);
  for (std::size_t k = 0; k < h.size(); ++k) {
    EXPECT_NEAR(ex.curve[k].energy_per_area, ex.closed_form[k], 1e-9 * ex.analysis.work) << h[k];
    const double z = h[k], s6 = std::pow(lj.sigma / z, 6);
    const double force = z < lj.cutoff ? rho * 4 * lj.epsilon * (12 * s6 * s6 - 6 * s6) / z : 0.0;
    EXPECT_NEAR(ex.fix_force_per_area[k], force, 1e-8 * std::abs(force) + 1e-14) << z;
  }
  EXPECT_NEAR(ex.analysis.work, rho * lj126_wall_depth(lj.epsilon, lj.sigma, lj.cutoff),
              1e-5 * ex.analysis.work);  // 0.002 A sampling: the parabola's error
}

}  // namespace
}  // namespace delam::properties
