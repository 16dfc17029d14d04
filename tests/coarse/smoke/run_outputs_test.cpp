// delam coarse run end to end: H5MD that h5py and MDAnalysis read (open and in-plane periodic),
// resume after kill -9 to the very same final state, the --resume error paths, and
// `delam coarse snapshot` of a killed run (the state at its step, measurable, its refusals).
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

const std::string kSmoke = std::string(DELAM_SOURCE_DIR) + "/inputs/smoke-two-particles.toml";

nlohmann::json h5md_report(const fs::path& file) {
  const CommandOutput out =
      run_command({"/usr/bin/python3",
                   std::string(DELAM_SOURCE_DIR) + "/tests/python/h5md_check.py", file.string()});
  EXPECT_TRUE(out.result.ok()) << out.output;
  const auto start = out.output.find("[{");
  if (start == std::string::npos) {
    ADD_FAILURE() << out.output;
    return {};
  }
  return nlohmann::json::parse(out.output.substr(start))[0];
}

TEST(CoarseRunOutputs, H5mdOpensInH5pyAndMdanalysisForOpenAndPeriodicSheets) {
  TempDir dir("delam-smoke-h5md");
  std::string periodic = read_text(kSmoke);
  periodic.replace(periodic.find("boundary = \"open\""), 17, "boundary = \"periodic\"");
  periodic.replace(periodic.find("name = \"smoke-two-particles\""), 28,
                   "name = \"smoke-periodic\"");
  write_text(dir / "periodic.toml", periodic);
  for (const auto& [scenario, label] :
       {std::pair{kSmoke, "open"}, {(dir / "periodic.toml").string(), "periodic"}}) {
    const fs::path out = dir / label;
    const CommandOutput r =
        run_delam({"coarse", "run", scenario, "-o", out.string(), "--steps", "30000", "-q"});
    ASSERT_TRUE(r.result.ok()) << r.output;
    const auto rep = h5md_report(out / "trajectory.h5");
    EXPECT_EQ(rep["h5md_version"], nlohmann::json::array({1, 1}));
    // The start state (step 0) and the 3 chunks (issue 9 section 10: the start was missing).
    EXPECT_EQ(rep["shapes"]["position"], nlohmann::json::array({4, 672, 3})) << rep.dump();
    EXPECT_EQ(rep["steps"], nlohmann::json::array({0, 10000, 20000, 30000}));
    EXPECT_EQ(rep["mda_first_step"], 0);
    // Unit strings exactly as docs/h5md.md gives them.
    EXPECT_EQ(rep["observable_units"]["energy_bond"], "eV");
    EXPECT_EQ(rep["observable_units"]["max_force"], "eV angstrom-1");
    EXPECT_EQ(rep["observable_units"]["max_displacement"], "angstrom");
    EXPECT_EQ(rep["shapes"]["stress"], nlohmann::json::array({1, 672, 6}));
    EXPECT_EQ(rep["units"]["position"], "angstrom");
    EXPECT_EQ(rep["units"]["stress"], "bar angstrom3");
    EXPECT_EQ(rep["time_unit"], "ps");
    EXPECT_EQ(rep["mda_n_atoms"], 672);
    EXPECT_EQ(rep["mda_n_frames"], 4);
    EXPECT_EQ(rep["mda_step"], 30000);
    EXPECT_LT(rep["mda_max_position_error"].get<double>(), 1e-4);  // MDAnalysis keeps float32
    for (const char* o :
         {"energy_bond", "energy_improper", "energy_wall", "max_force", "max_displacement"})
      EXPECT_TRUE(rep["observables"].contains(o)) << o;
    if (std::string(label) == "periodic") {
      EXPECT_EQ(rep["boundary"], nlohmann::json::array({"periodic", "periodic", "periodic"}));
      EXPECT_EQ(rep["delam_boundary"], nlohmann::json::array({"periodic", "periodic", "none"}));
      EXPECT_TRUE(rep["has_edges"]);
      EXPECT_EQ(rep["edges_unit"], "angstrom");
      EXPECT_EQ(rep["edges_step_is_position_step"], true) << "H5MD: must be a hard link";
      EXPECT_EQ(rep["edges_time_is_position_time"], true) << "H5MD: must be a hard link";
    } else {
      EXPECT_EQ(rep["boundary"], nlohmann::json::array({"none", "none", "none"}));
      EXPECT_TRUE(rep["mda_dimensions"].is_null());
    }
    std::ifstream manifest(out / "run.json");
    EXPECT_EQ(nlohmann::json::parse(manifest)["outputs"]["trajectory_h5md"], "trajectory.h5");
  }
}

/// Starts `argv` (a coarse run writing `partial`) and kills it with SIGKILL once its first
/// checkpoint exists: true when it was killed there (not ended by itself, not timed out).
::testing::AssertionResult killed_after_first_checkpoint(const std::vector<std::string>& argv,
                                                         const fs::path& partial) {
  const pid_t pid = spawn_quietly(argv);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(partial / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const bool checkpointed = fs::exists(partial / "checkpoint.bin");
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!checkpointed) return ::testing::AssertionFailure() << "no checkpoint within 120 s";
  if (!WIFSIGNALED(status))
    return ::testing::AssertionFailure() << "the run ended before it could be killed";
  return ::testing::AssertionSuccess();
}

TEST(CoarseRunOutputs, ResumeAfterKill9EndsInTheSameFinalState) {
  TempDir dir("delam-smoke-resume");
  const std::vector<std::string> common{
      "coarse", "run", kSmoke, "--steps", "40000", "--checkpoint-steps", "10000", "-q"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a{DELAM_BINARY};
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // Uninterrupted reference.
  const auto whole = with({"-o", (dir / "whole").string()});
  ASSERT_TRUE(run_command(whole).result.ok());
  // Killed with SIGKILL once its first checkpoint exists, then resumed.
  const fs::path out = dir / "killed", partial = dir / "killed.partial";
  ASSERT_TRUE(killed_after_first_checkpoint(with({"-o", out.string()}), partial));
  EXPECT_FALSE(fs::exists(out));
  const CommandOutput resumed = run_command(with({"-o", out.string(), "--resume"}));
  ASSERT_TRUE(resumed.result.ok()) << resumed.output;
  EXPECT_EQ(read_text(out / "final.data"), read_text(dir / "whole" / "final.data"));
  EXPECT_EQ(read_text(out / "final.dump"), read_text(dir / "whole" / "final.dump"));
  std::ifstream summary(out / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(summary)["resumed"], true);
  EXPECT_FALSE(fs::exists(partial));
}

TEST(CoarseRunOutputs, ResumeRefusesNothingToResumeAndCorruptedCheckpoints) {
  TempDir dir("delam-smoke-resume-bad");
  CommandOutput r = run_delam({"coarse", "run", kSmoke, "-o", (dir / "none").string(), "--resume"});
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("nothing to resume"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "none.partial"));

  fs::create_directories(dir / "bad.partial");
  write_text(dir / "bad.partial" / "scenario.toml", read_text(kSmoke));
  write_text(dir / "bad.partial" / "checkpoint.bin", "DELAMCKP garbage that is no checkpoint");
  r = run_delam({"coarse", "run", kSmoke, "-o", (dir / "bad").string(), "--resume"});
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("checkpoint.bin: corrupted checkpoint: checksum mismatch"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line: " << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad"));

  write_text(dir / "other.toml", read_text(kSmoke) + "\n# edited\n");
  fs::create_directories(dir / "diff.partial");
  write_text(dir / "diff.partial" / "scenario.toml", read_text(kSmoke));
  r = run_delam(
      {"coarse", "run", (dir / "other.toml").string(), "-o", (dir / "diff").string(), "--resume"});
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("differs from the scenario of the interrupted run"), std::string::npos)
      << r.output;
}

/// The tokens of every atom line of a LAMMPS text dump, without the columns named in `skip`.
std::vector<std::string> dump_atom_tokens(const fs::path& dump,
                                          const std::vector<std::string>& skip) {
  std::istringstream in(read_text(dump));
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  std::istringstream header(line.substr(11));
  std::vector<bool> keep;
  for (std::string c; header >> c;)
    keep.push_back(std::find(skip.begin(), skip.end(), c) == skip.end());
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::size_t k = 0;
    for (std::string t; row >> t; ++k)
      if (k < keep.size() && keep[k]) out.push_back(t);
  }
  return out;
}

TEST(CoarseRunOutputs, SnapshotOfAKilledRunIsItsStateAtThatStepAndIsMeasuredAsASnapshot) {
  TempDir dir("delam-smoke-snapshot");
  const fs::path out = dir / "killed", partial = dir / "killed.partial", snap = dir / "snap";
  ASSERT_TRUE(
      killed_after_first_checkpoint({DELAM_BINARY, "coarse", "run", kSmoke, "--steps", "60000",
                                     "--checkpoint-steps", "10000", "-q", "-o", out.string()},
                                    partial));

  // DIR names DIR.partial when only that exists; the last complete frame by default.
  CommandOutput r = run_delam({"coarse", "snapshot", out.string(), "-o", snap.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  const auto message = [](const fs::path& d) {
    std::ifstream in(d / "run.json");
    const nlohmann::json m = nlohmann::json::parse(in);
    EXPECT_EQ(m["status"], "snapshot");
    return m["message"].get<std::string>();
  };
  EXPECT_NE(message(snap).find("not the protocol's final state"), std::string::npos);
  r = run_delam({"measure", snap.string(), "-o", (dir / "measured").string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_NE(r.output.find("SNAPSHOT OF AN UNFINISHED RUN"), std::string::npos) << r.output;

  // The frame at the checkpoint's step (one frame per 10,000-step chunk, the first at step 0)
  // has the checkpoint's velocities: every column is what a run stopped at that step writes.
  const std::string m0 = message(snap), key = "checkpoint is at step ";
  const std::string key2 = "checkpoint at step ";
  const auto at =
      m0.find(key) != std::string::npos ? m0.find(key) + key.size() : m0.find(key2) + key2.size();
  const std::int64_t checkpoint_step = std::stoll(m0.substr(at));
  ASSERT_EQ(checkpoint_step % 10000, 0) << m0;
  const fs::path at_checkpoint = dir / "snap-checkpoint";
  r = run_delam({"coarse", "snapshot", partial.string(), "-o", at_checkpoint.string(), "--frame",
                 std::to_string(checkpoint_step / 10000)});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_NE(message(at_checkpoint).find("velocities from the checkpoint"), std::string::npos);
  const fs::path whole = dir / "whole";
  r = run_delam({"coarse", "run", kSmoke, "--steps", std::to_string(checkpoint_step), "-q", "-o",
                 whole.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_EQ(read_text(at_checkpoint / "final.dump"), read_text(whole / "final.dump"));
  // Any other frame: the positions and per-particle energies are still exact.
  const std::vector<std::string> velocity_dependent{"fx",  "fy",  "fz",  "sxx", "syy",
                                                    "szz", "sxy", "sxz", "syz"};
  r = run_delam({"coarse", "snapshot", partial.string(), "-o", (dir / "snap-first").string(),
                 "--frame", "1"});
  ASSERT_TRUE(r.result.ok()) << r.output;
  const fs::path stopped = dir / "stopped-10000";
  r = run_delam({"coarse", "run", kSmoke, "--steps", "10000", "-q", "-o", stopped.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  const auto got = dump_atom_tokens(dir / "snap-first" / "final.dump", velocity_dependent);
  EXPECT_EQ(got.size(), 672u * 6u);
  EXPECT_EQ(got, dump_atom_tokens(stopped / "final.dump", velocity_dependent));

  // Refused, with one line and nothing written: an existing output, a complete run, a frame
  // that is not there, and a record that does not fit the run's scenario (another sheet size).
  const auto refused = [&](std::vector<std::string> args, const std::string& why,
                           const fs::path& not_written) {
    const CommandOutput e = run_delam(args);
    EXPECT_EQ(e.result.exit_code, 1) << e.output;
    EXPECT_NE(e.output.find(why), std::string::npos) << e.output;
    EXPECT_EQ(e.output.find('\n'), e.output.size() - 1) << "one line: " << e.output;
    if (!not_written.empty()) {
      EXPECT_FALSE(fs::exists(not_written)) << not_written;
    }
  };
  refused({"coarse", "snapshot", partial.string(), "-o", snap.string()}, "snap", {});
  refused({"coarse", "snapshot", whole.string(), "-o", (dir / "s2").string()},
          "the run is complete", dir / "s2");
  refused({"coarse", "snapshot", partial.string(), "-o", (dir / "s3").string(), "--frame", "99"},
          "frame 99 not there", dir / "s3");
  const fs::path other = dir / "other.partial";
  fs::create_directories(other);
  fs::copy_file(partial / "run.json", other / "run.json");
  fs::copy_file(partial / "trajectory.record", other / "trajectory.record");
  std::string wider = read_text(kSmoke);
  wider.replace(wider.find("size_nm = [12.0, 12.0]"), 22, "size_nm = [14.0, 12.0]");
  write_text(other / "scenario.toml", wider);
  refused({"coarse", "snapshot", other.string(), "-o", (dir / "s4").string()}, "does not fit",
          dir / "s4");
  EXPECT_EQ(read_text(partial / "trajectory.record").size(),
            read_text(other / "trajectory.record").size())
      << "the run's own record is left as it was";
}

/// The smoke scenario on another lattice (A) and/or sheet size (nm), named `name`.
std::string smoke_variant(const std::string& name, double lattice_A, double size_nm = 12.0) {
  std::string t = read_text(kSmoke);
  t.replace(t.find("name = \"smoke-two-particles\""), 28, "name = \"" + name + "\"");
  t.replace(t.find("size_nm = [12.0, 12.0]"), 22, fmt::format("size_nm = [{0}, {0}]", size_nm));
  return t + fmt::format("lattice = {}\n", lattice_A);
}

/// z (A) of every atom of a LAMMPS data file written by delam (id order).
std::vector<double> data_heights(const fs::path& data) {
  std::istringstream in(read_text(data));
  std::string line;
  while (std::getline(in, line) && line.rfind("Atoms", 0) != 0) {
  }
  std::getline(in, line);  // blank
  std::vector<double> z;
  while (std::getline(in, line) && !line.empty()) {
    std::istringstream row(line);
    double v[6];
    for (double& x : v) row >> x;  // id mol type x y z
    z.push_back(v[5]);
  }
  return z;
}

TEST(CoarseFromRun, StartsFromACoarserRunsFinalStateAndRecordsWhere) {
  TempDir dir("delam-smoke-from");
  write_text(dir / "coarse.toml", smoke_variant("smoke-a10", 10.0));
  const fs::path coarse = dir / "coarse";
  ASSERT_TRUE(run_delam({"coarse", "run", (dir / "coarse.toml").string(), "-o", coarse.string(),
                         "--integrator", "fast", "-q"})
                  .result.ok());
  // --steps 0: the start state itself, the coarse state interpolated onto the 5 A lattice.
  const fs::path start = dir / "start";
  const CommandOutput r = run_delam(
      {"coarse", "run", kSmoke, "--from", coarse.string(), "-o", start.string(), "--steps", "0"});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_NE(r.output.find("start: the final state of " + fs::absolute(coarse).string() +
                          " (lattice 10 A, 168 particles), interpolated"),
            std::string::npos)
      << r.output;
  const auto manifest = nlohmann::json::parse(read_text(start / "run.json"));
  EXPECT_EQ(manifest["provenance"]["start"], "from_run");
  EXPECT_EQ(manifest["provenance"]["from_run"], fs::absolute(coarse).string());
  EXPECT_EQ(manifest["provenance"]["from_lattice_A"], "10");
  EXPECT_EQ(manifest["provenance"]["velocities"], "zero (not carried from the source run)");
  const auto summary = nlohmann::json::parse(read_text(start / "summary.json"));
  EXPECT_EQ(summary["start"]["from_scenario"], "smoke-a10");
  EXPECT_EQ(summary["lattice"]["particles"], 672);
  EXPECT_EQ(summary["kinetic_eV"], 0.0);
  // Piecewise-linear interpolation is a convex combination: the heights stay in the source's
  // range, and the tent's top (on the 2 nm particles, ~20 A) is carried over.
  const auto zc = data_heights(coarse / "final.data"), zf = data_heights(start / "final.data");
  ASSERT_EQ(zc.size(), 168u);
  ASSERT_EQ(zf.size(), 672u);
  const auto [cmin, cmax] = std::minmax_element(zc.begin(), zc.end());
  const auto [fmin, fmax] = std::minmax_element(zf.begin(), zf.end());
  EXPECT_GE(*fmin, *cmin - 1e-9);
  EXPECT_LE(*fmax, *cmax + 1e-9);
  EXPECT_GT(*fmax, *cmax - 1.0);
  // And the fine run goes on from there to its criterion.
  const fs::path fine = dir / "fine";
  const CommandOutput f = run_delam({"coarse", "run", kSmoke, "--from", coarse.string(), "-o",
                                     fine.string(), "--integrator", "fast", "-q"});
  ASSERT_TRUE(f.result.ok()) << f.output;
  EXPECT_EQ(nlohmann::json::parse(read_text(fine / "summary.json"))["criterion"]["met"], true);
}

TEST(CoarseFromRun, RefusesRunsThatDoNotCoverThisSheetOrPointOutside) {
  TempDir dir("delam-smoke-from-bad");
  write_text(dir / "small.toml", smoke_variant("smoke-small", 10.0, 8.0));
  const fs::path small = dir / "small";
  ASSERT_TRUE(run_delam({"coarse", "run", (dir / "small.toml").string(), "-o", small.string(),
                         "--steps", "0", "-q"})
                  .result.ok());
  auto refused = [&](const fs::path& from, const std::string& why) {
    const fs::path out = dir / "out";
    const CommandOutput r =
        run_delam({"coarse", "run", kSmoke, "--from", from.string(), "-o", out.string(), "-q"});
    EXPECT_EQ(r.result.exit_code, 1) << r.output;
    EXPECT_EQ(r.output.rfind("delam: error: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line: " << r.output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(dir / "out.partial"));
  };
  refused(small, "does not cover");
  refused(dir.path(), "not a delam run directory");
  // run.json naming a file outside the run directory.
  fs::copy(small, dir / "escape", fs::copy_options::recursive);
  std::string m = read_text(dir / "escape" / "run.json");
  m.replace(m.find("\"final.data\""), 12, "\"../small/final.data\"");
  write_text(dir / "escape" / "run.json", m);
  refused(dir / "escape", "leaves the run directory");
  fs::create_symlink(fs::absolute(small / "final.data"), dir / "escape" / "link.data");
  m.replace(m.find("\"../small/final.data\""), 21, "\"link.data\"");
  write_text(dir / "escape" / "run.json", m);
  // Refused by the confinement every run.json reader shares (common/confined_path.hpp).
  refused(dir / "escape", "outside the run directory");
}

TEST(CoarseFromRun, ResumeAfterKill9ContinuesFromTheSameStart) {
  TempDir dir("delam-smoke-from-resume");
  write_text(dir / "coarse.toml", smoke_variant("smoke-a10", 10.0));
  const fs::path coarse = dir / "coarse";
  ASSERT_TRUE(run_delam({"coarse", "run", (dir / "coarse.toml").string(), "-o", coarse.string(),
                         "--steps", "20000", "-q"})
                  .result.ok());
  const std::vector<std::string> common{"coarse",        "run",     kSmoke,  "--from",
                                        coarse.string(), "--steps", "40000", "--checkpoint-steps",
                                        "10000",         "-q"};
  auto with = [&](std::vector<std::string> extra, bool from = true) {
    std::vector<std::string> a{DELAM_BINARY};
    a.insert(a.end(), common.begin(), common.end());
    if (!from) a.erase(a.begin() + 4, a.begin() + 6);
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_TRUE(run_command(with({"-o", (dir / "whole").string()})).result.ok());
  const fs::path out = dir / "killed", partial = dir / "killed.partial";
  ASSERT_TRUE(killed_after_first_checkpoint(with({"-o", out.string()}), partial));
  // Without its --from the resume is refused, in one line, and the partial run kept.
  const CommandOutput bad = run_command(with({"-o", out.string(), "--resume"}, false));
  EXPECT_EQ(bad.result.exit_code, 1);
  EXPECT_NE(bad.output.find("the run started --from this run: give the same --from"),
            std::string::npos)
      << bad.output;
  EXPECT_TRUE(fs::exists(partial / "checkpoint.bin"));
  const CommandOutput resumed = run_command(with({"-o", out.string(), "--resume"}));
  ASSERT_TRUE(resumed.result.ok()) << resumed.output;
  EXPECT_EQ(read_text(out / "final.data"), read_text(dir / "whole" / "final.data"));
  EXPECT_EQ(nlohmann::json::parse(read_text(out / "summary.json"))["resumed"], true);
}

}  // namespace
}  // namespace delam::test
