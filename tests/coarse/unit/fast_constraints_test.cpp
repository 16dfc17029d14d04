// The fast integrator's extrapolation jumps against the one-sided constraints (issue 24, 5).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "delam/coarse/run.hpp"
#include "delam/common/error.hpp"
#include "delam/common/units.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::coarse {
namespace {

// A sheet coasting down onto the substrate (or onto a particle) on its own momentum, slowed
// only by a weak drag: with no adhesion, no particle in the way and a rigid translation (no
// bond, bend or edge spring is strained) every particle follows z(t) = z_end + (z0 - z_end)
// exp(-t / tau), tau = m / gamma, towards z_end = z0 - v0 tau. The decay is exactly the
// geometric one the fast integrator extrapolates (ratio exp(-T / tau) per half chunk T = 2.5 ps),
// and z_end lies below the plane: the damped run stops on the wall (z ~ 1 A, its range), but a
// linear extrapolation knows no wall. With tau = 24 ps, v0 tau = 3 A from z0 = 2.5 A: the head
// chunk moves 0.56 A (hand-over at 1 A), the first tail chunk 0.46 A, and its jump (8.7 times
// the last half-chunk's 0.22 A, under the 2 A cap) takes the sheet from z = 1.48 A to -0.42 A.
// On main the run died there: "particle 1 is at or below the substrate plane".
constexpr double kTau = 24.0;    // ps
constexpr double kTravel = 3.0;  // v0 tau, A
constexpr double kAbove = 2.5;   // start height above the surface, A

scenario::Scenario coasting(const std::string& particles) {
  const double gamma = 1.0 / (kTau * metal::ftm2v);  // m = 1 g/mol
  return scenario::parse_scenario(fmt::format(R"(schema = 1
name = "coasting"
[sheet]
size_nm = [3.0, 3.0]
{}
[coarse]
edge_band_nm = 0.5
adhesion_force = 0.0
damping = {:.17g}
)",
                                              particles, gamma),
                                  "coasting.toml");
}

/// The sheet at `z0` (A) coasting down at v0 = kTravel / kTau.
System coasting_sheet(const scenario::Scenario& s, double z0) {
  System sys = build_flat_sheet(s);
  for (Vec3& x : sys.state.x) x.z = z0;
  for (Vec3& v : sys.state.v) v = {0, 0, -kTravel / kTau};
  return sys;
}

RunOutcome run(System& sys, const scenario::Scenario& s, Integrator integrator) {
  RunSettings st;
  st.integrator = integrator;
  st.quiet = true;
  st.checkpoint_minutes = 0;
  st.fast_handover = 1.0;
  test::TempDir dir;
  return run_to_state(sys, s.source_hash, s.coarse, st, dir / "checkpoint.bin", false, {});
}

double lowest(const System& sys) {
  double z = sys.state.x[0].z;
  for (const Vec3& x : sys.state.x) z = std::min(z, x.z);
  return z;
}

TEST(FastConstraints, AJumpNeverCrossesTheSubstratePlane) {
  const auto s = coasting("");
  System fast = coasting_sheet(s, kAbove), damped = coasting_sheet(s, kAbove);
  RunOutcome f;
  ASSERT_NO_THROW(f = run(fast, s, Integrator::fast));  // main: "at or below the substrate plane"
  EXPECT_TRUE(f.criterion_met);
  // The first jump (1.9 A down from 1.48 A) may close at most half the 0.48 A gap to the wall's
  // 1 A range; even one chunk's worth (0.37 A) would not, so it is not made and the sheet goes
  // on coasting in damped chunks: onto the wall, which returns it (a harmonic wall, and so weak
  // a drag that the bounce is nearly elastic) to rest above it.
  EXPECT_GE(f.fast_jumps_rejected, 1);
  const RunOutcome d = run(damped, s, Integrator::damped);
  ASSERT_TRUE(d.criterion_met);
  // Physical, and the damped run's state: the sheet at rest above the wall's range (2.46 A).
  EXPECT_GT(lowest(fast), 1.0);
  double dz = 0;
  for (std::size_t i = 0; i < fast.state.x.size(); ++i)
    dz = std::max(dz, std::abs(fast.state.x[i].z - damped.state.x[i].z));
  EXPECT_LT(dz, 0.2) << "fast and damped end " << dz << " A apart";
  EXPECT_LT(f.steps, d.steps);
}

TEST(FastConstraints, AJumpNeverEntersAParticle) {
  // The same coasting sheet over a 1.5 nm particle at the centre: the sheet's middle coasts
  // onto the sphere's top (z = 15 A), and the extrapolation would take it 1.9 A inside.
  const auto s = coasting("[[particles]]\ncenter_nm = [0.0, 0.0]\ndiameter_nm = 1.5\n");
  const double top = 15.0;
  System fast = coasting_sheet(s, top + kAbove);
  const SphereIndenter& ind = fast.model.indenters.at(0);
  RunOutcome f;
  ASSERT_NO_THROW(f = run(fast, s, Integrator::fast));
  EXPECT_TRUE(f.criterion_met);
  EXPECT_GE(f.fast_jumps_shortened + f.fast_jumps_rejected, 1);
  // Physical: no sheet particle inside the sphere beyond the contact depth of its load (the
  // sheet comes to rest on it: zero adhesion, so the contact carries nothing).
  double deepest = 0;
  for (const Vec3& x : fast.state.x)
    deepest = std::max(deepest, ind.radius - norm(fast.model.box.delta(x, ind.center)));
  EXPECT_LT(deepest, 0.05) << "a sheet particle ends " << deepest << " A inside the particle";
}

}  // namespace
}  // namespace delam::coarse
