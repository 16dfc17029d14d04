// `delam scalar run` end to end on a reduced two-protrusion scenario, then `delam measure` on its
// run directory: real measured values (two separate round delaminated regions, no joined pair);
// bad input refused before any output exists; a run killed with SIGKILL resumes to the same result.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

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

TEST(ScalarSmoke, ResumeAfterKill9EndsInTheSameResult) {
  TempDir dir("delam-scalar-resume");
  const auto with = [&](const std::string& out, bool resume) {
    std::vector<std::string> a{DELAM_BINARY, "scalar", "run", kScenario, "-o", out, "-q"};
    if (resume) a.push_back("--resume");
    return a;
  };
  ASSERT_TRUE(run_command(with((dir / "whole").string(), false)).result.ok());
  const json whole = json::parse(read_text(dir / "whole/summary.json"));
  ASSERT_GE(whole["iterations"].get<int>(), 4);

  // Killed once the checkpoint of its second solve exists, then resumed.
  const fs::path out = dir / "killed", checkpoint = dir / "killed.partial/checkpoint.json";
  const pid_t pid = spawn_quietly(with(out.string(), false));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int done = 0;
  while (done < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    try {  // written atomically: a file that exists is whole
      if (fs::exists(checkpoint)) done = json::parse(read_text(checkpoint))["iterations"];
    } catch (const std::exception&) {  // renamed away between exists and read
    }
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  ASSERT_GE(done, 2);
  EXPECT_FALSE(fs::exists(out));
  const json ck = json::parse(read_text(checkpoint));
  EXPECT_EQ(ck["format"], "delam-scalar-checkpoint");
  EXPECT_EQ(ck["version"], 1);
  EXPECT_LT(ck["iterations"].get<int>(), whole["iterations"].get<int>());

  const auto resumed = run_command(with(out.string(), true));
  ASSERT_TRUE(resumed.result.ok()) << resumed.output;
  EXPECT_EQ(read_text(out / "final.dump"), read_text(dir / "whole/final.dump"));
  EXPECT_EQ(read_text(out / "final.vtu"), read_text(dir / "whole/final.vtu"));
  const json summary = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary["resumed"], true);
  EXPECT_EQ(whole["resumed"], false);
  for (const char* key : {"iterations", "factorizations", "changes_per_iteration", "sites",
                          "residual_eV_per_nm3", "energy_eV"})
    EXPECT_EQ(summary[key], whole[key]) << key;
  EXPECT_FALSE(fs::exists(out / "checkpoint.json"));
  EXPECT_FALSE(fs::exists(dir / "killed.partial"));
}

TEST(ScalarSmoke, ResumeRefusesWhatCannotContinueThisRun) {
  TempDir dir("delam-scalar-resume-bad");
  auto r = run_delam({"scalar", "run", kScenario, "-o", "none", "--resume"}, dir.path());
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("nothing to resume"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "none.partial"));

  // A checkpoint from a run of this scenario, then damaged in three ways.
  const auto with_checkpoint = [&](const std::string& name, const std::string& text) {
    fs::create_directories(dir / (name + ".partial"));
    write_text(dir / (name + ".partial/scenario.toml"), read_text(kScenario));
    write_text(dir / (name + ".partial/checkpoint.json"), text);
    return run_delam({"scalar", "run", kScenario, "-o", name, "--resume"}, dir.path());
  };
  r = with_checkpoint("garbage", "{\"format\": \"delam-scalar-checkpoint\", ");
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("garbage.partial/checkpoint.json: not a delam scalar checkpoint"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line: " << r.output;
  const json base = {{"format", "delam-scalar-checkpoint"}, {"version", 2}};
  r = with_checkpoint("future", base.dump());
  EXPECT_NE(r.output.find("version"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("this delam reads version 1"), std::string::npos) << r.output;
  json other = base;
  other["version"] = 1;
  other["scenario_hash"] = "0000000000000000";
  r = with_checkpoint("other", other.dump());
  EXPECT_NE(r.output.find("belongs to another scenario"), std::string::npos) << r.output;
  for (const char* name : {"garbage", "future", "other"}) {
    EXPECT_FALSE(fs::exists(dir / name)) << name;
    EXPECT_TRUE(fs::exists(dir / (std::string(name) + ".partial/checkpoint.json"))) << name;
  }

  write_text(dir / "edited.toml", read_text(kScenario) + "\n# edited\n");
  fs::create_directories(dir / "diff.partial");
  write_text(dir / "diff.partial/scenario.toml", read_text(kScenario));
  r = run_delam({"scalar", "run", "edited.toml", "-o", "diff", "--resume"}, dir.path());
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("differs from the scenario of the interrupted run"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace delam::test
