// coarse::derive_constants: coarsening = 1 is the scenario's model bit for bit; c scales every
// per-particle constant by c^2, the step by c and the protocol's intervals by 1/c; the key's
// bad values are refused with file, line, key and value; `scenario check` prints the set.
#include "delam/coarse/constants.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "delam/coarse/model.hpp"
#include "delam/coarse/stability.hpp"
#include "delam/common/error.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::coarse {
namespace {

std::string with_coarse(const std::string& coarse_lines) {
  return R"(schema = 1
name = "t"
[sheet]
size_nm = [40.0, 40.0]
layers = 2
boundary = "open"
[[particles]]
center_nm = [-7.5, 0.0]
diameter_nm = 8.0
[[nuclei]]
from_nm = [-15.0, 10.0]
to_nm = [-5.0, 10.0]
width_nm = 4.0
force = 0.01
[coarse]
)" + coarse_lines;
}

scenario::Scenario parse(const std::string& coarse_lines) {
  return scenario::parse_scenario(with_coarse(coarse_lines), "case.toml");
}

TEST(CoarseConstants, CoarseningOneIsTheScenariosModelBitForBit) {
  const scenario::Scenario s = parse("");
  const scenario::Scenario one = parse("coarsening = 1\n");
  const System a = build_flat_sheet(s), b = build_flat_sheet(one);
  EXPECT_EQ(a.state.x, b.state.x);
  const scenario::CoarseParams& p = s.coarse;
  const Constants k = derive_constants(one);
  EXPECT_EQ(k.lattice, p.lattice);
  EXPECT_EQ(k.k_s, 2 * p.k_stretch);
  EXPECT_EQ(k.k_b, 8 * p.k_bend);
  EXPECT_EQ(k.mass, p.mass);
  EXPECT_EQ(k.damping, p.damping);
  EXPECT_EQ(k.adhesion_force, p.adhesion_force);
  EXPECT_EQ(k.wall_epsilon, p.wall_epsilon);
  EXPECT_EQ(k.indent_k, p.indent_k);
  EXPECT_EQ(k.edge_spring_k, p.edge_spring_k);
  EXPECT_EQ(k.nucleus_force.at(0), s.nuclei[0].force);
  EXPECT_EQ(k.stress_area, p.stress_area);
  EXPECT_EQ(k.timestep, p.timestep);
  EXPECT_EQ(k.snapshot_interval, p.snapshot_interval);
  EXPECT_EQ(k.max_steps, p.max_steps);
  EXPECT_EQ(a.model.mass, b.model.mass);
  EXPECT_EQ(a.model.timestep, p.timestep);
  EXPECT_EQ(a.model.improper.k, b.model.improper.k);
  EXPECT_EQ(a.model.nuclei[0].members, b.model.nuclei[0].members);
  EXPECT_EQ(a.model.edge.members, b.model.edge.members);
  EXPECT_EQ(max_angular_frequency(s), max_angular_frequency(one));
}

TEST(CoarseConstants, CoarseningScalesPerParticleConstantsByCSquaredAndTimeByC) {
  for (double c : {0.5, 2.0, 4.0}) {
    const scenario::Scenario s = parse(fmt::format("coarsening = {}\n", c));
    const scenario::CoarseParams& p = s.coarse;  // the c = 1 values, as written
    const Constants k = derive_constants(s);
    const double c2 = c * c;
    EXPECT_DOUBLE_EQ(k.lattice, c * 5.0);
    EXPECT_DOUBLE_EQ(scenario::coarse_lattice(s).a, c * 5.0);
    EXPECT_DOUBLE_EQ(k.k_s, 2 * p.k_stretch);  // the continuum constants do not move
    EXPECT_DOUBLE_EQ(k.k_b, 8 * p.k_bend);
    EXPECT_DOUBLE_EQ(k.mass, c2 * p.mass);
    EXPECT_DOUBLE_EQ(k.damping, c2 * p.damping);
    EXPECT_DOUBLE_EQ(k.adhesion_force, c2 * p.adhesion_force);
    EXPECT_DOUBLE_EQ(k.wall_epsilon, c2 * p.wall_epsilon);
    EXPECT_DOUBLE_EQ(k.indent_k, c2 * p.indent_k);
    EXPECT_DOUBLE_EQ(k.edge_spring_k, c2 * p.edge_spring_k);
    EXPECT_DOUBLE_EQ(k.nucleus_force.at(0), c2 * 0.01);
    EXPECT_DOUBLE_EQ(k.stress_area, c2 * p.stress_area);
    EXPECT_DOUBLE_EQ(k.stress_volume, c2 * p.stress_area * p.layer_thickness * 2);
    EXPECT_DOUBLE_EQ(k.timestep, c * p.timestep);
    EXPECT_EQ(k.snapshot_interval, std::llround(10000 / c));
    EXPECT_DOUBLE_EQ(k.snapshot_interval * k.timestep, 10000 * p.timestep);  // physical time
    EXPECT_DOUBLE_EQ(k.rest_height, p.wall_cutoff - p.adhesion_force / (2 * p.wall_epsilon));
    // the model, its step bound and its deck take them from here
    const System sys = build_flat_sheet(s);
    EXPECT_DOUBLE_EQ(sys.model.mass, k.mass);
    EXPECT_DOUBLE_EQ(sys.model.timestep, k.timestep);
    EXPECT_DOUBLE_EQ(sys.model.bond.r0, k.lattice);
    EXPECT_DOUBLE_EQ(sys.model.nuclei[0].force.z, k.nucleus_force[0]);
    EXPECT_DOUBLE_EQ(sys.model.stress_volume, k.stress_volume);
    // the bonds' frequency falls by c (dt grows by c); the wall's, sqrt(2 eps / m), does not
    const StepBound b = step_bound(s), b1 = step_bound(parse(""));
    EXPECT_NEAR(b.lambda_wall / k.mass, b1.lambda_wall / p.mass, 1e-12);
    // the sheet's highest mode is the in-plane bond mode 12 k_s, independent of a' (the power
    // iteration's last digits differ)
    EXPECT_NEAR(b.lambda_sheet, b1.lambda_sheet, 1e-6 * b1.lambda_sheet);
    EXPECT_NEAR(b.lambda_sheet, 12 * k.k_s, 1e-6 * 12 * k.k_s);
    EXPECT_DOUBLE_EQ(b.timestep, k.timestep);
    // coarsened() is idempotent and keeps text and hash
    const scenario::Scenario cs = coarsened(s);
    EXPECT_EQ(cs.coarse.coarsening, 1.0);
    EXPECT_EQ(cs.source_hash, s.source_hash);
    EXPECT_DOUBLE_EQ(derive_constants(cs).mass, k.mass);
    EXPECT_DOUBLE_EQ(derive_constants(coarsened(cs)).timestep, k.timestep);
  }
}

TEST(CoarseConstants, LjAdhesionEpsilonPerParticleScalesWithTheCarbonsItStandsFor) {
  const scenario::Scenario s1 = parse("adhesion = \"lj\"\n");
  const scenario::Scenario s2 = parse("adhesion = \"lj\"\ncoarsening = 2\n");
  EXPECT_DOUBLE_EQ(derive_constants(s2).lj_epsilon, 4 * derive_constants(s1).lj_epsilon);
  EXPECT_DOUBLE_EQ(derive_constants(s2).carbons_per_particle,
                   4 * derive_constants(s1).carbons_per_particle);
  EXPECT_DOUBLE_EQ(derive_constants(s2).lj_sigma, derive_constants(s1).lj_sigma);
}

TEST(CoarseConstants, ApproachForceIsPerParticleScaledByCSquaredAndLjOnly) {
  const scenario::Scenario s1 = parse("adhesion = \"lj\"\napproach_force = 0.008\n");
  const scenario::Scenario s4 =
      parse("adhesion = \"lj\"\napproach_force = 0.008\ncoarsening = 0.25\n");
  EXPECT_DOUBLE_EQ(derive_constants(s1).approach_force, 0.008);
  EXPECT_DOUBLE_EQ(derive_constants(s4).approach_force, 0.0625 * 0.008);
  EXPECT_DOUBLE_EQ(coarsened(s4).coarse.approach_force, 0.0625 * 0.008);
  EXPECT_DOUBLE_EQ(derive_constants(parse("adhesion = \"lj\"\n")).approach_force, 0.0);
  // the constant adhesion pulls the sheet down itself: the key is refused there, with its line
  try {
    parse("approach_force = 0.008\n");
    FAIL() << "approach_force with the constant adhesion was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("case.toml:16: coarse.approach_force = 0.008:"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("coarse.approach_force"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("adhesion = \"lj\" only"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse("adhesion = \"lj\"\napproach_force = -1\n"), InputError);
}

TEST(CoarseConstants, BadCoarseningIsRefusedWithFileLineKeyAndValue) {
  for (const char* v : {"0", "-1", "100", "\"2\""}) {
    try {
      parse(fmt::format("coarsening = {}\n", v));
      ADD_FAILURE() << "accepted coarsening = " << v;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("case.toml:16"), std::string::npos) << m;
      EXPECT_NE(m.find("coarse.coarsening"), std::string::npos) << m;
    }
  }
  // a sheet that a coarse lattice leaves under 4 x 4 particles is refused before any run
  try {
    scenario::parse_scenario(R"(schema = 1
name = "t"
[sheet]
size_nm = [6.0, 6.0]
[coarse]
coarsening = 4
)",
                             "small.toml");
    ADD_FAILURE() << "accepted a 3 x 3 lattice";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("20 A lattice"), std::string::npos) << e.what();
  }
}

TEST(CoarseConstants, ResolutionFiguresAndWarningsFollowTheLattice) {
  const Resolution r1 = resolution(parse(""));
  EXPECT_DOUBLE_EQ(r1.spacings_per_radius, 40.0 / 5.0);
  EXPECT_DOUBLE_EQ(r1.spacings_per_nucleus, 40.0 / 5.0);
  // l = (kappa / p)^(1/3), kappa = sqrt 3 x 8 k_bend, p = f / (sqrt 3 a^2 / 2)
  const double l = std::cbrt(std::sqrt(3.0) * 8 / (0.001 / (std::sqrt(3.0) / 2 * 25)));
  EXPECT_NEAR(r1.wrinkle_width_A, 2 * l, 1e-9);
  const Resolution r4 = resolution(parse("coarsening = 4\n"));
  EXPECT_DOUBLE_EQ(r4.spacings_per_radius, 2.0);
  EXPECT_NEAR(r4.wrinkle_width_A, r1.wrinkle_width_A, 1e-9);  // a property of the continuum
  auto warnings = [](const std::vector<std::string>& lines) {
    int n = 0;
    for (const std::string& s : lines) n += s.rfind("warning:", 0) == 0;
    return n;
  };
  EXPECT_EQ(warnings(describe_coarse_model(parse(""))), 0);
  EXPECT_GE(warnings(describe_coarse_model(parse("coarsening = 4\n"))), 1);
}

}  // namespace
}  // namespace delam::coarse
