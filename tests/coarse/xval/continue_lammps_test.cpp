// Issue 9 §9: a finished coarse run continues in LAMMPS as exactly the same system. `run 0` on
// the run directory's continue.lmp reproduces every energy term, the kinetic energy and the max
// |F| of the run's summary.json (the edge band and spring anchors come from the start state, as
// in the run; read_data final.data alone anchors the springs at the final positions).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delam/coarse/commands.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string scenario_toml(const std::string& boundary) {
  return fmt::format(R"(schema = 1
name = "continue-{0}"
[sheet]
size_nm = [12.0, 12.0]
boundary = "{0}"
[[particles]]
center_nm = [-2.5, 0.0]
diameter_nm = 2.0
[[particles]]
center_nm = [2.5, -1.0]
diameter_nm = 2.0
[[nuclei]]
from_nm = [-4.5, 3.0]
to_nm = [-1.0, 4.0]
width_nm = 1.0
force = 0.01
[coarse]
edge_band_nm = 2.0
adhesion_force = 0.01
)",
                     boundary);
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

class ContinueInLammps : public ::testing::TestWithParam<std::string> {};

TEST_P(ContinueInLammps, Run0ReproducesTheRunsEnergiesAndMaxForce) {
  TempDir dir("delam-xval-continue");
  write_text(dir / "s.toml", scenario_toml(GetParam()));
  const scenario::Scenario s = scenario::read_scenario(dir / "s.toml");
  coarse::RunOptions o;
  o.run.steps = 6000;  // mid-relaxation: moving, every term active
  o.run.quiet = true;
  std::ostringstream report;
  coarse::run_scenario(s, dir / "run", o, report);
  const json summary = json::parse(read_text(dir / "run/summary.json"));
  const json manifest = json::parse(read_text(dir / "run/run.json"));
  ASSERT_EQ(manifest["outputs"]["continue_input"], "continue.lmp");

  const CommandOutput out = run_lammps(dir / "run", "continue.lmp", {"-log", "none"});
  ASSERT_TRUE(out.result.ok()) << out.output;
  const std::vector<std::string> names = {"bond", "improper", "wall",      "indent",  "adhesion",
                                          "edge", "nuclei",   "potential", "kinetic", "max_force"};
  // "delam-continue step N bond v improper v ..."
  const auto at = out.output.find("delam-continue step ");
  ASSERT_NE(at, std::string::npos) << out.output;
  std::istringstream line(out.output.substr(at, out.output.find('\n', at) - at));
  std::string tag, word;
  std::int64_t step = 0;
  line >> tag >> word >> step;
  EXPECT_EQ(step, summary["steps"].get<std::int64_t>());
  std::map<std::string, double> lmp;
  while (line >> word) line >> lmp[word];
  for (const std::string& n : names) ASSERT_TRUE(lmp.count(n)) << n;

  const json& e = summary["energy_eV"];
  const std::map<std::string, std::string> key = {
      {"bond", "bond"},     {"improper", "improper"},  {"wall", "wall"},
      {"indent", "indent"}, {"adhesion", "adhesion"},  {"edge", "edge_springs"},
      {"nuclei", "nuclei"}, {"potential", "potential"}};
  for (const auto& [mine, theirs] : key) {
    const double want = e[theirs].get<double>();
    EXPECT_LT(rel(lmp[mine], want), 1e-9) << mine << ": LAMMPS " << lmp[mine] << " run " << want;
  }
  if (GetParam() == "open") {
    EXPECT_GT(e["edge_springs"].get<double>(), 1e-6) << "the edge springs are stretched";
    EXPECT_GT(e["wall"].get<double>(), 0.0);
  }
  EXPECT_NE(e["nuclei"].get<double>(), 0.0);
  EXPECT_GT(e["indent"].get<double>(), 0.0);
  EXPECT_LT(rel(lmp["kinetic"], summary["kinetic_eV"].get<double>()), 1e-9);
  EXPECT_LT(rel(lmp["max_force"], summary["max_force_eV_per_A"].get<double>()), 1e-8)
      << "LAMMPS " << lmp["max_force"] << " run " << summary["max_force_eV_per_A"];
  std::fprintf(stderr, "[%s] edge %.10g eV, max |F| %.6g eV/A (LAMMPS %.6g)\n", GetParam().c_str(),
               e["edge_springs"].get<double>(), summary["max_force_eV_per_A"].get<double>(),
               lmp["max_force"]);
}

INSTANTIATE_TEST_SUITE_P(Sheets, ContinueInLammps, ::testing::Values("open", "periodic"));

}  // namespace
}  // namespace delam::test
