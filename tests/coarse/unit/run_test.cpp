// coarse runs: fast lands where damped lands, FIRE converges, thread-count independence,
// checkpoints, VTK output.
#include "delam/coarse/run.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "delam/coarse/checkpoint.hpp"
#include "delam/coarse/vtk.hpp"
#include "delam/common/error.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::coarse {
namespace {

scenario::Scenario small(double size_nm, const std::string& extra = "") {
  return scenario::parse_scenario(fmt::format(R"(schema = 1
name = "small"
[sheet]
size_nm = [{0}, {0}]
[[particles]]
center_nm = [-1.2, 0.0]
diameter_nm = 1.5
[[particles]]
center_nm = [1.2, 0.3]
diameter_nm = 1.5
[coarse]
edge_band_nm = 1.5
{1}
)",
                                              size_nm, extra),
                                  "small.toml");
}

RunOutcome run(System& sys, const scenario::Scenario& s, Integrator integrator, int threads = 1,
               std::optional<std::int64_t> steps = {}) {
  RunSettings st;
  st.integrator = integrator;
  st.threads = threads;
  st.quiet = true;
  st.steps = steps;
  st.checkpoint_minutes = 0;
  test::TempDir dir;
  return run_to_state(sys, s.source_hash, s.coarse, st, dir / "checkpoint.bin", false, {});
}

TEST(Run, FastLandsWhereDampedLands) {
  const auto s = small(6.0);
  System damped = build_flat_sheet(s), fast = build_flat_sheet(s);
  const RunOutcome d = run(damped, s, Integrator::damped), f = run(fast, s, Integrator::fast);
  ASSERT_TRUE(d.criterion_met);
  ASSERT_TRUE(f.criterion_met);
  EXPECT_GT(f.fire_iterations, 0);  // it extrapolated
  EXPECT_LT(f.steps, d.steps);
  double dz = 0, dxy = 0;
  for (std::size_t i = 0; i < damped.state.x.size(); ++i) {
    dz = std::max(dz, std::abs(damped.state.x[i].z - fast.state.x[i].z));
    dxy = std::max({dxy, std::abs(damped.state.x[i].x - fast.state.x[i].x),
                    std::abs(damped.state.x[i].y - fast.state.x[i].y)});
  }
  // The damped run stops once it moves < 0.01 A per 10^4 steps, short of the equilibrium that the
  // fast path reaches; the issue's bound for "the same state" is 0.2 A in height.
  EXPECT_LT(dz, 0.2) << "heights differ by " << dz << " A";
  EXPECT_LT(dxy, 0.2);
  EXPECT_LT(f.max_force, 1e-5);
}

TEST(Run, FireReachesItsForceTolerance) {
  const auto s = small(5.0);
  System sys = build_flat_sheet(s);
  FireOptions fo;
  fo.force_tolerance = 1e-4;
  fo.quiet = true;
  const FireResult r = minimize_fire(sys, fo);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.max_force, 1e-4);
  // An equilibrium: resting on the two particles (top at 15 A).
  double zmax = 0;
  for (const Vec3& x : sys.state.x) zmax = std::max(zmax, x.z);
  EXPECT_GT(zmax, 14.0);
  EXPECT_LT(zmax, 15.1);
}

TEST(Run, DampedTrajectoryIsBitwiseIndependentOfTheThreadCount) {
  const auto s = small(80.0);  // 160 x 185 particles: large enough for two threads to be used
  System one = build_flat_sheet(s), two = build_flat_sheet(s);
  run(one, s, Integrator::damped, 1, 300);
  run(two, s, Integrator::damped, 2, 300);
  ASSERT_EQ(one.state.x.size(), 29600u);
  for (std::size_t i = 0; i < one.state.x.size(); ++i) {
    ASSERT_EQ(one.state.x[i], two.state.x[i]) << i;
    ASSERT_EQ(one.state.v[i], two.state.v[i]) << i;
  }
}

TEST(Run, ResumingAFromCheckpointIsBitwiseTheSameRun) {
  const auto s = small(6.0, "snapshot_interval = 2000\n");
  System whole = build_flat_sheet(s);
  run(whole, s, Integrator::damped, 1, 8000);

  test::TempDir dir;
  RunSettings st;
  st.quiet = true;
  st.steps = 4000;
  st.checkpoint_steps = 2000;
  st.checkpoint_minutes = 0;
  System first = build_flat_sheet(s);
  run_to_state(first, s.source_hash, s.coarse, st, dir / "checkpoint.bin", false,
               {});  // "killed" at 4000
  st.steps = 8000;
  System resumed = build_flat_sheet(s);
  const RunOutcome r =
      run_to_state(resumed, s.source_hash, s.coarse, st, dir / "checkpoint.bin", true, {});
  EXPECT_TRUE(r.resumed);
  for (std::size_t i = 0; i < whole.state.x.size(); ++i)
    ASSERT_EQ(whole.state.x[i], resumed.state.x[i]) << i;
}

// The lj wall of model A at smoke size (cutoff 4 A) does not reach the flat start (start_gap
// above the 15 A particles): without the approach stage the sheet stays where it started; with
// it the sheet is pushed down to the wall, the push is removed, and the run ends in an
// equilibrium of the pure lj model (no push energy, the sheet on the lj minimum 2^(1/6) sigma).
const char* kLjShortRange =
    "adhesion = \"lj\"\nadhesion_lj_sigma = 1.0\nadhesion_lj_cutoff = 4.0\n";

TEST(Run, LjApproachStagePushesTheSheetToTheWallThenRunsThePureLjModel) {
  const auto floating = small(6.0, kLjShortRange);
  System f = build_flat_sheet(floating);
  const RunOutcome rf = run(f, floating, Integrator::damped);
  ASSERT_TRUE(rf.criterion_met);
  double zmin = 1e9;
  for (const Vec3& x : f.state.x) zmin = std::min(zmin, x.z);
  EXPECT_GT(zmin, 14.0) << "without the approach stage the sheet should not reach the wall";
  EXPECT_EQ(rf.energy.adhesion, 0.0);
  EXPECT_EQ(rf.approach_steps, 0);

  const auto s = small(6.0, std::string(kLjShortRange) + "approach_force = 0.008543\n");
  System sys = build_flat_sheet(s);
  const RunOutcome r = run(sys, s, Integrator::damped);
  ASSERT_TRUE(r.approach_criterion_met);
  ASSERT_TRUE(r.criterion_met);
  EXPECT_GT(r.approach_steps, 0);
  EXPECT_LT(r.approach_steps, r.steps);   // the pure lj protocol ran after it
  EXPECT_TRUE(sys.model.nuclei.empty());  // the push is gone from the model
  EXPECT_EQ(r.energy.nuclei, 0.0);
  const double h_min = std::pow(2.0, 1.0 / 6.0);  // the lj minimum, A
  int on_wall = 0;
  double lowest = 1e9;
  for (const Vec3& x : sys.state.x) {
    on_wall += std::abs(x.z - h_min) < 0.05;
    lowest = std::min(lowest, x.z);
  }
  EXPECT_NEAR(lowest, h_min, 0.05);
  // measured: 24 of the 168 particles (the rest drapes over the two 1.5 nm particles)
  EXPECT_GE(on_wall, 20) << "the sheet should lie on the lj minimum away from the particles";
  EXPECT_LT(r.energy.adhesion, -0.3 * static_cast<double>(on_wall));  // eps ~ 0.34 eV each

  // --steps ends the stage on the criterion too and cuts the same trajectory: a run stopped
  // inside the stage and resumed from its checkpoint is bitwise the uninterrupted one
  const auto sc = small(
      6.0, std::string(kLjShortRange) + "approach_force = 0.008543\nsnapshot_interval = 2000\n");
  System whole = build_flat_sheet(sc);
  const RunOutcome rw = run(whole, sc, Integrator::damped, 1, 12000);
  ASSERT_GT(rw.approach_steps, 2000);
  ASSERT_LT(rw.approach_steps, 12000);
  test::TempDir dir;
  RunSettings st;
  st.quiet = true;
  st.steps = 2000;
  st.checkpoint_steps = 2000;
  st.checkpoint_minutes = 0;
  System first = build_flat_sheet(sc);
  run_to_state(first, sc.source_hash, sc.coarse, st, dir / "checkpoint.bin", false, {});
  st.steps = 12000;
  System resumed = build_flat_sheet(sc);
  const RunOutcome rr =
      run_to_state(resumed, sc.source_hash, sc.coarse, st, dir / "checkpoint.bin", true, {});
  EXPECT_TRUE(rr.resumed);
  EXPECT_EQ(rr.approach_steps, rw.approach_steps);
  for (std::size_t i = 0; i < whole.state.x.size(); ++i)
    ASSERT_EQ(whole.state.x[i], resumed.state.x[i]) << i;
}

TEST(Run, CheckpointsRefuseCorruptionAndOtherScenarios) {
  test::TempDir dir;
  Checkpoint c;
  c.scenario_hash = 42;
  c.integrator = "damped";
  c.x = {{1, 2, 3}};
  c.v = {{0, 0, 0}};
  write_checkpoint(dir / "ck.bin", c);
  EXPECT_EQ(read_checkpoint(dir / "ck.bin").x[0], (Vec3{1, 2, 3}));
  std::string bytes = test::read_text(dir / "ck.bin");
  bytes[bytes.size() / 2] ^= 0x5a;
  test::write_text(dir / "bad.bin", bytes);
  try {
    read_checkpoint(dir / "bad.bin");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupted checkpoint: checksum mismatch"),
              std::string::npos)
        << e.what();
  }
  test::write_text(dir / "junk.bin", "not a checkpoint at all");
  EXPECT_THROW(read_checkpoint(dir / "junk.bin"), InputError);
  // A checkpoint of another scenario is refused.
  const auto s = small(7.0);
  System sys = build_flat_sheet(s);
  RunSettings st;
  st.quiet = true;
  EXPECT_THROW(run_to_state(sys, s.source_hash, s.coarse, st, dir / "ck.bin", true, {}),
               InputError);
}

TEST(Run, ExplodingRunsAreStoppedWithTheStepAndParticle) {
  const auto s = small(5.0, "indent_k = 1e12\n");  // a rock-hard sphere: the contact explodes
  System sys = build_flat_sheet(s);
  try {
    run(sys, s, Integrator::damped, 1, 20000);
    FAIL() << "expected the run to explode";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("step "), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle "), std::string::npos) << msg;
  }
}

template <class T>
T little_endian(const char* p) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// The byte layout of final.vtu; tests/python/check_vtu.py opens it with VTK and meshio.
TEST(Run, VtuMeshParsesBackWithHeightStressAndIds) {
  const auto s = small(5.0);
  System sys = build_flat_sheet(s);
  for (std::size_t i = 0; i < sys.state.x.size(); ++i)
    sys.state.x[i].z = 3.0 + 0.01 * static_cast<double>(i);
  const auto tris = sheet_triangles(*sys.lattice);
  EXPECT_EQ(tris.size(),
            static_cast<std::size_t>(2 * (sys.lattice->nx - 1) * (sys.lattice->ny - 1)));
  std::vector<double> trace(sys.state.x.size(), 1.5);
  test::TempDir dir;
  write_vtu(dir / "m.vtu", sys, tris, trace, "test mesh -- with dashes");
  const std::string text = test::read_text(dir / "m.vtu");
  ASSERT_EQ(text.rfind("<?xml version=\"1.0\"?>\n<!-- test mesh - with dashes -->\n", 0), 0u);
  const std::size_t n = sys.state.x.size();
  EXPECT_NE(
      text.find(fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">", n, tris.size())),
      std::string::npos);
  const auto blob = text.find("<AppendedData encoding=\"raw\">\n_");
  ASSERT_NE(blob, std::string::npos);
  const char* p = text.data() + blob + std::strlen("<AppendedData encoding=\"raw\">\n_");
  ASSERT_EQ(little_endian<std::uint64_t>(p), 8 * n);  // height_A block
  EXPECT_DOUBLE_EQ(little_endian<double>(p + 8 + 8 * 7), sys.state.x[7].z);
  p += 8 + 8 * n;
  ASSERT_EQ(little_endian<std::uint64_t>(p), 8 * n);  // stress_trace_GPa block
  EXPECT_DOUBLE_EQ(little_endian<double>(p + 8), 1.5);
  p += 8 + 8 * n;
  ASSERT_EQ(little_endian<std::uint64_t>(p), 8 * n);  // id block
  EXPECT_EQ(little_endian<std::int64_t>(p + 8 + 8 * 3), sys.ids[3]);
  EXPECT_NE(text.rfind("\n</AppendedData>\n</VTKFile>\n"), std::string::npos);
}

}  // namespace
}  // namespace delam::coarse
