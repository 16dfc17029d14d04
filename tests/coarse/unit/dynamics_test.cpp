// Damped velocity Verlet: reversibility and energy conservation without damping, dissipation with
// it, and the paper's stop criterion.
#include "delam/coarse/dynamics.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "delam/coarse/protocol.hpp"
#include "delam/coarse/stability.hpp"
#include "delam/common/error.hpp"
#include "delam/common/units.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::coarse {
namespace {

scenario::Scenario scenario_with(const std::string& coarse_extra) {
  return scenario::parse_scenario(R"(schema = 1
name = "dyn"
[sheet]
size_nm = [6.0, 6.0]
boundary = "open"
[[particles]]
center_nm = [0.0, 0.0]
diameter_nm = 2.0
[coarse]
edge_band_nm = 1.0
)" + coarse_extra,
                                  "dyn.toml");
}

double total_energy(const System& sys, DampedDynamics& md) {
  return md.energies().potential() + kinetic_energy(sys);
}

TEST(Dynamics, WithoutDampingVerletIsTimeReversible) {
  const auto s = scenario_with("damping = 0.0\n");
  System sys = build_flat_sheet(s);
  test::flat_in_contact(sys, 3, 0.05, 2.0);
  sys.model = build_model(s, scenario::coarse_lattice(s), sys.state.x);
  const std::vector<Vec3> x0 = sys.state.x;
  DampedDynamics md(sys);
  md.run(500);
  EXPECT_GT(max_displacement(sys.state.x, x0), 0.1);
  for (Vec3& v : sys.state.v) v = -v;
  md.run(500);
  EXPECT_LT(max_displacement(sys.state.x, x0), 1e-9);
}

/// Largest |E(t) - E(0)| over 1 ps of undamped dynamics of a rough, hot, free-floating sheet.
double energy_error(double timestep) {
  const auto s = scenario_with(fmt::format(
      "damping = 0.0\nedge_spring_k = 0.0\nstart_gap = 30.0\ntimestep = {}\n", timestep));
  System sys = build_flat_sheet(s);
  test::Random rng(5);
  for (std::size_t i = 0; i < sys.state.x.size(); ++i) {
    sys.state.x[i] +=
        Vec3{rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)};
    sys.state.v[i] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  }
  DampedDynamics md(sys);
  const double e0 = total_energy(sys, md);
  const auto steps = static_cast<std::int64_t>(std::llround(0.1 / timestep));
  double worst = 0;
  for (int k = 0; k < 10; ++k) {
    md.run(steps);
    worst = std::max(worst, std::abs(total_energy(sys, md) - e0));
  }
  return worst;
}

TEST(Dynamics, WithoutDampingTheEnergyErrorIsSecondOrderInTheTimestep) {
  const double coarse_dt = energy_error(0.0005), fine_dt = energy_error(0.00025);
  EXPECT_GT(coarse_dt / fine_dt, 3.0) << coarse_dt << " " << fine_dt;
  EXPECT_LT(coarse_dt / fine_dt, 5.0) << coarse_dt << " " << fine_dt;
}

TEST(Dynamics, UnstableTimestepsAreRejectedWithTheMassNeeded) {
  // omega_max dt: n = 1 and 5 are stable at 1 g/mol and the paper's 0.5 fs; n = 10 is not.
  auto scen = [](int layers, double mass) {
    return scenario::parse_scenario(
        fmt::format("schema = 1\nname = \"s\"\n[sheet]\nsize_nm = [20.0, 20.0]\n"
                    "layers = {}\n[coarse]\nmass = {}\n",
                    layers, mass),
        "s.toml");
  };
  EXPECT_NEAR(max_angular_frequency(scen(1, 1.0)) * 0.0005, 0.764, 0.01);
  EXPECT_NO_THROW(check_timestep_stability(scen(5, 1.0)));
  try {
    check_timestep_stability(scen(10, 1.0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "coarse.mass = 1: timestep 0.0005 ps is unstable for 10 layer(s)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(check_timestep_stability(scen(10, 2.7)));
}

TEST(Dynamics, DampingDissipatesEnergy) {
  const auto s = scenario_with("");
  System sys = build_flat_sheet(s);
  test::flat_in_contact(sys, 7, 0.05, 2.0);
  sys.model = build_model(s, scenario::coarse_lattice(s), sys.state.x);
  DampedDynamics md(sys);
  double last = total_energy(sys, md);
  for (int k = 0; k < 10; ++k) {
    md.run(100);
    const double e = total_energy(sys, md);
    EXPECT_LT(e, last);
    last = e;
  }
}

TEST(Dynamics, TerminalVelocityOfTheFallingSheet) {
  // A free flat sheet under the adhesion force reaches v = F / gamma (0.001 / 5e-4 = 2 A/ps).
  auto s = scenario::parse_scenario(R"(schema = 1
name = "fall"
[sheet]
size_nm = [4.0, 4.0]
[coarse]
edge_band_nm = 1.0
edge_spring_k = 0.0
start_gap = 50.0
)",
                                    "fall.toml");
  System sys = build_flat_sheet(s);
  DampedDynamics md(sys);
  md.run(10000);  // 5 ps, ~24 damping times m / (gamma ftm2v)
  for (const Vec3& v : sys.state.v) EXPECT_NEAR(v.z, -2.0, 1e-6);
}

TEST(Dynamics, ParticleThroughTheSubstrateIsReportedWithStepAndParticle) {
  const auto s = scenario_with("wall_epsilon = 1e-6\n");
  System sys = build_flat_sheet(s);
  for (Vec3& x : sys.state.x) x.z = 0.5;
  for (Vec3& v : sys.state.v) v = {0, 0, -100.0};
  DampedDynamics md(sys);
  try {
    md.run(100);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("step "), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle 1 is at or below the substrate"), std::string::npos) << msg;
  }
}

TEST(Protocol, StopsWhenNothingMovesAndSaysWhenItDidNot) {
  // A flat sheet at the wall's equilibrium height z = r_c - f/(2 eps): nothing moves.
  auto s = scenario::parse_scenario(R"(schema = 1
name = "rest"
[sheet]
size_nm = [4.0, 4.0]
[coarse]
edge_band_nm = 1.0
snapshot_interval = 500
)",
                                    "rest.toml");
  System sys = build_flat_sheet(s);
  for (Vec3& x : sys.state.x) x.z = 1.0 - 0.001 / 2;
  ProtocolOptions opt;
  opt.snapshot_interval = 500;
  opt.tolerance = 0.01;
  opt.max_steps = 5000;
  opt.quiet = true;
  ProtocolResult r = run_damped_protocol(sys, opt);
  EXPECT_TRUE(r.criterion_met);
  EXPECT_EQ(r.steps, 500);
  EXPECT_LT(r.max_force, 1e-9);

  System falling = build_flat_sheet(s);  // starts above: moves 1 A/chunk and more
  opt.max_steps = 1000;
  r = run_damped_protocol(falling, opt);
  EXPECT_FALSE(r.criterion_met);
  EXPECT_EQ(r.steps, 1000);
  EXPECT_GT(r.last_max_displacement, 0.01);
}

}  // namespace
}  // namespace delam::coarse
