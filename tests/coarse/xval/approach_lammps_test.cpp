// The lj approach stage (coarse.approach_force, docs/model.md) in the exported deck: `delam
// coarse run` and the deck of `delam coarse export-lammps`, run by the real lmp, end the stage at
// the same step and land on the same state (the push unfixed, then the pure lj protocol).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delam/coarse/commands.hpp"
#include "delam/io/lammps_dump.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
using nlohmann::json;

// Two 1.5 nm particles, model A's smoke-size lj wall (cutoff 4 A: out of reach of the flat start
// 17 A up), model A's press_force per CG particle as the push; a short criterion chunk keeps it
// to a few thousand steps.
constexpr const char* kScenario = R"(schema = 1
name = "approach-xval"
[sheet]
size_nm = [6.0, 6.0]
[[particles]]
center_nm = [-1.2, 0.0]
diameter_nm = 1.5
[[particles]]
center_nm = [1.2, 0.3]
diameter_nm = 1.5
[coarse]
edge_band_nm = 1.5
adhesion = "lj"
adhesion_lj_sigma = 1.0
adhesion_lj_cutoff = 4.0
approach_force = 0.008543
snapshot_interval = 2000
)";

TEST(CoarseApproachParity, NativeRunAndExportedDeckEndTheStageAndTheRunAlike) {
  TempDir dir("delam-xval-approach");
  write_text(dir / "s.toml", kScenario);
  const scenario::Scenario s = scenario::read_scenario(dir / "s.toml");
  coarse::RunOptions o;
  o.run.quiet = true;
  std::ostringstream report;
  coarse::run_scenario(s, dir / "run", o, report);
  const json summary = json::parse(read_text(dir / "run/summary.json"));
  ASSERT_TRUE(summary["criterion"]["met"].get<bool>());
  const auto approach_end = summary["approach"]["ended_at_step"].get<std::int64_t>();
  ASSERT_GT(approach_end, 0);
  ASSERT_LT(approach_end, summary["steps"].get<std::int64_t>());

  coarse::export_lammps(s, dir / "deck", report);
  const CommandOutput out = run_lammps(dir / "deck", "in.coarse.lmp", {"-log", "none"});
  ASSERT_TRUE(out.result.ok()) << out.output;
  const std::string done = fmt::format("delam-approach done at step {}:", approach_end);
  EXPECT_NE(out.output.find(done), std::string::npos) << "expected \"" << done << "\"";
  const std::string met =
      fmt::format("delam-criterion met at step {}", summary["steps"].get<std::int64_t>());
  EXPECT_NE(out.output.find(met), std::string::npos) << "expected \"" << met << "\"";

  const auto mine = io::read_dump((dir / "run/final.dump").string()).back();
  const auto theirs = io::read_dump((dir / "deck/final.dump").string()).back();
  double err = 0, zmin = 1e9;
  for (const char* col : {"x", "y", "z"}) {  // an open sheet: no image flags
    const auto a = dump_column(mine, col), b = dump_column(theirs, col);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      err = std::max(err, std::abs(a[i] - b[i]));
      if (std::string(col) == "z") zmin = std::min(zmin, a[i]);
    }
  }
  EXPECT_LT(zmin, 1.2);  // on the lj wall (minimum 1.12 A), not floating at 17 A
  EXPECT_LT(err, 1e-6) << "max coordinate difference " << err << " A";
  std::fprintf(stderr, "approach ended at step %lld of %lld; max |dx| vs LAMMPS %.2e A\n",
               static_cast<long long>(approach_end),
               static_cast<long long>(summary["steps"].get<std::int64_t>()), err);
}

}  // namespace
}  // namespace delam::test
