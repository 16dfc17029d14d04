// `delam scalar run` end to end on a reduced two-protrusion scenario, then `delam measure` on its
// run directory: real measured values (two separate round delaminated regions, no joined pair);
// bad input refused before any output exists.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::string kScenario = std::string(DELAM_SOURCE_DIR) + "/inputs/scalar-smoke.toml";

TEST(ScalarSmoke, RunThenMeasureGivesTwoSeparateRoundRegions) {
  TempDir dir("delam-scalar-smoke");
  const auto run = run_delam({"scalar", "run", kScenario, "-o", "run", "-q"}, dir.path());
  ASSERT_TRUE(run.result.ok()) << run.output;
  EXPECT_NE(run.output.find("converged after"), std::string::npos) << run.output;
  for (const char* f : {"run.json", "summary.json", "final.dump", "final.vtu", "scenario.toml"})
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  EXPECT_FALSE(
      fs::exists(dir / "run/final.vtk"));  // no legacy VTK (tests/python/check_scalar_vtu.py)
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
  const json manifest = json::parse(read_text(dir / "run/run.json"));
  EXPECT_EQ(manifest["model"], "scalar");
  EXPECT_EQ(manifest["outputs"]["final_dump"], "final.dump");
  EXPECT_EQ(manifest["outputs"]["final_vtu"], "final.vtu");
  const json summary = json::parse(read_text(dir / "run/summary.json"));
  EXPECT_TRUE(summary["converged"].get<bool>());
  EXPECT_EQ(summary["lattice"]["sites"], 22500);
  EXPECT_GT(summary["iterations"].get<int>(), 2);
  EXPECT_LT(summary["residual_eV_per_nm3"].get<double>(), 1e-6);
  EXPECT_GT(summary["sites"]["free"].get<int>(), 100);
  EXPECT_GT(summary["energy_eV"]["tension"].get<double>(), 0);
  EXPECT_GT(summary["energy_eV"]["bending"].get<double>(), 0);
  const double zmax_nm = summary["z_range_nm"][1].get<double>();

  const auto measure = run_delam({"measure", "run", "-o", "m"}, dir.path());
  ASSERT_TRUE(measure.result.ok()) << measure.output;
  EXPECT_NE(measure.output.find("22500 scalar atoms"), std::string::npos) << measure.output;
  const json m = json::parse(read_text(dir / "m/metrics.json"));
  // The sheet rests on the substrate away from the protrusions and reaches their 2 nm tops (the
  // sites nearest a centre lie 0.25 nm off it: 1 + sqrt(1 - 0.0625) = 1.968 nm).
  EXPECT_NEAR(m["z_conformed_A"].get<double>(), 0.0, 0.5);
  EXPECT_NEAR(m["max_height_A"].get<double>(), 10 * zmax_nm, 1.0);  // grid interpolation
  EXPECT_NEAR(m["max_height_A"].get<double>(), 19.5, 1.0);
  // Delaminated (h > 2 A), but only around the protrusions: 7 % of the sheet.
  const double fraction = m["delaminated_fraction"].get<double>();
  EXPECT_GT(fraction, 0.03);
  EXPECT_LT(fraction, 0.15);
  // Two round regions that do not join: no ridge, no joined pair, and the sheet midway between
  // the protrusions is below the delamination threshold.
  EXPECT_EQ(m["ridges"].size(), 0u) << m["ridges"].dump();
  EXPECT_EQ(m["joined_particle_pairs"], json::array());
  EXPECT_LT(std::abs(m["center_height_A"].get<double>()), 2.0);
  EXPECT_GT(m["center_height_A"].get<double>(), 0.5);  // but lifted: the attached tails add up
}

TEST(ScalarSmoke, BadInputIsRefusedBeforeAnyOutput) {
  TempDir dir("delam-scalar-bad");
  write_text(dir / "nuclei.toml",
             "schema = 1\nname = \"n\"\n[sheet]\nsize_nm = [30.0, 30.0]\n[[nuclei]]\n"
             "from_nm = [-5.0, 0.0]\nto_nm = [5.0, 0.0]\nwidth_nm = 1.0\n");
  auto r = run_delam({"scalar", "run", "nuclei.toml", "-o", "out"}, dir.path());
  EXPECT_FALSE(r.result.ok());
  EXPECT_NE(r.output.find("delam: error: nuclei.toml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.partial"));

  write_text(dir / "key.toml",
             "schema = 1\nname = \"k\"\n[sheet]\nsize_nm = [30.0, 30.0]\n[scalar]\nzstar = 1.0\n");
  r = run_delam({"scalar", "run", "key.toml", "-o", "out"}, dir.path());
  EXPECT_FALSE(r.result.ok());
  EXPECT_NE(r.output.find("key.toml:6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scalar.zstar"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));

  fs::create_directories(dir / "full");
  write_text(dir / "full/keep.txt", "user data\n");
  r = run_delam({"scalar", "run", kScenario, "-o", "full", "-q"}, dir.path());
  EXPECT_FALSE(r.result.ok());
  EXPECT_EQ(read_text(dir / "full/keep.txt"), "user data\n");
  EXPECT_FALSE(fs::exists(dir / "full.partial"));
}

}  // namespace
}  // namespace delam::test
