// Issue 9 end to end through the CLI: nothing lost (a refused --resume leaves DIR.partial as it
// was; no command writes over its inputs; -o normalised or refused before any work), a run that
// dies says so in run.json, a run stopped by --steps says so, and usage errors are one line with
// exit status 2 that name the option, the value and the allowed range.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

const std::string kInputs = std::string(DELAM_SOURCE_DIR) + "/inputs";
const std::string kSmoke = kInputs + "/smoke-two-particles.toml";

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

/// Every file below `dir` with its bytes: "as it was" means this map is unchanged.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return files;
}

/// A real interrupted run: DIR.partial with scenario.toml, run.json "running", checkpoint.bin
/// and trajectory.record, as `kill -9` leaves it.
fs::path interrupted_run(const TempDir& dir, const std::string& name, int signal = SIGKILL) {
  const fs::path out = dir / name, partial = dir / (name + ".partial");
  std::vector<std::string> args{
      DELAM_BINARY,         "coarse", "run", kSmoke, "-o", out.string(), "--steps", "2000000",
      "--checkpoint-steps", "10000",  "-q"};
  const pid_t pid = spawn_quietly(args);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(partial / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(fs::exists(partial / "checkpoint.bin"));
  EXPECT_TRUE(fs::exists(partial / "trajectory.record"));
  return out;
}

TEST(Reliability, ARefusedResumeLeavesThePartialRunExactlyAsItWas) {
  TempDir dir("delam-smoke-refused-resume");
  const fs::path base = interrupted_run(dir, "base");
  const fs::path base_partial = dir / "base.partial";
  write_text(dir / "other.toml", read_text(kSmoke) + "\n# another scenario\n");
  struct Case {
    std::string name, scenario, expect;
    std::function<void(const fs::path&)> damage;
  };
  const std::vector<Case> cases{
      {"different-scenario", (dir / "other.toml").string(),
       "differs from the scenario of the interrupted run", [](const fs::path&) {}},
      {"truncated-checkpoint", kSmoke, "checkpoint.bin: corrupted checkpoint",
       [](const fs::path& p) {
         const std::string ck = read_text(p / "checkpoint.bin");
         write_text(p / "checkpoint.bin", ck.substr(0, ck.size() / 2));
       }},
      {"random-checkpoint", kSmoke, "checkpoint.bin: corrupted checkpoint",
       [](const fs::path& p) {
         Random r(7);
         std::string noise(4096, '\0');
         for (char& c : noise) c = static_cast<char>(r.uniform(0, 255));
         write_text(p / "checkpoint.bin", noise);
       }},
  };
  for (const Case& c : cases) {
    const fs::path partial = dir / (c.name + ".partial");
    fs::copy(base_partial, partial, fs::copy_options::recursive);
    c.damage(partial);
    const auto before = snapshot(partial);
    const CommandOutput r =
        run_delam({"coarse", "run", c.scenario, "-o", (dir / c.name).string(), "--resume", "-q"});
    EXPECT_EQ(r.result.exit_code, 1) << c.name << ": " << r.output;
    EXPECT_EQ(lines_of(r.output).size(), 1u) << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.name << ": " << r.output;
    ASSERT_TRUE(fs::is_directory(partial)) << c.name << ": the interrupted run was deleted";
    EXPECT_EQ(snapshot(partial), before) << c.name;
    EXPECT_FALSE(fs::exists(dir / c.name));
  }
  // A fresh run (no --resume) onto the interrupted one is refused, not a reason to delete it.
  const auto before = snapshot(base_partial);
  const CommandOutput fresh =
      run_delam({"coarse", "run", kSmoke, "-o", base.string(), "--steps", "10", "-q"});
  EXPECT_EQ(fresh.result.exit_code, 1) << fresh.output;
  EXPECT_NE(fresh.output.find("base.partial: exists"), std::string::npos) << fresh.output;
  EXPECT_EQ(snapshot(base_partial), before);
}

TEST(Reliability, ATruncatedTrajectoryRecordIsNamedAndTheRunMarkedFailed) {
  TempDir dir("delam-smoke-truncated-record");
  const fs::path out = interrupted_run(dir, "run");
  const fs::path partial = dir / "run.partial", record = partial / "trajectory.record";
  const std::string bytes = read_text(record);
  ASSERT_GT(bytes.size(), 100u);
  write_text(record, bytes.substr(0, 100));  // less than the one frame every checkpoint covers
  const std::string checkpoint = read_text(partial / "checkpoint.bin");
  const CommandOutput r = run_delam({"coarse", "run", kSmoke, "-o", out.string(), "--resume"});
  EXPECT_EQ(r.result.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("delam: error: " + record.string() + ": truncated"), std::string::npos)
      << r.output;
  const auto manifest = read_json(partial / "run.json");
  EXPECT_EQ(manifest["status"], "failed");
  EXPECT_NE(manifest["message"].get<std::string>().find("trajectory.record: truncated"),
            std::string::npos)
      << manifest.dump();
  EXPECT_EQ(read_text(partial / "checkpoint.bin"), checkpoint);  // kept: nothing else lost
}

TEST(Reliability, ARunThatDiesInItsOutputsLeavesRunJsonFailedWithTheReason) {
  TempDir dir("delam-smoke-dies");
  const fs::path out = interrupted_run(dir, "run");
  // final.vtu cannot be renamed into place over a directory: the run fails after its dynamics,
  // while writing its outputs.
  fs::create_directories(dir / "run.partial" / "final.vtu" / "blocker");
  const CommandOutput r = run_delam(
      {"coarse", "run", kSmoke, "-o", out.string(), "--resume", "--steps", "20000", "-q"});
  EXPECT_EQ(r.result.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("final.vtu"), std::string::npos) << r.output;
  const auto manifest = read_json(dir / "run.partial" / "run.json");
  EXPECT_EQ(manifest["status"], "failed") << manifest.dump();
  EXPECT_NE(manifest["message"].get<std::string>().find("final.vtu"), std::string::npos)
      << manifest.dump();
  EXPECT_FALSE(fs::exists(out));
}

TEST(Reliability, ARunStoppedByASignalSaysSoInRunJson) {
  TempDir dir("delam-smoke-sigterm");
  const fs::path out = interrupted_run(dir, "run", SIGTERM);
  const auto manifest = read_json(dir / "run.partial" / "run.json");
  EXPECT_EQ(manifest["status"], "failed") << manifest.dump();
  EXPECT_NE(manifest["message"].get<std::string>().find("interrupted by a signal"),
            std::string::npos)
      << manifest.dump();
  EXPECT_TRUE(fs::exists(dir / "run.partial" / "checkpoint.bin"));
  const CommandOutput r = run_delam(
      {"coarse", "run", kSmoke, "-o", out.string(), "--resume", "--steps", "20000", "-q"});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_EQ(read_json(out / "run.json")["status"], "complete");
  EXPECT_FALSE(fs::exists(out / ".delam-interrupted"));
}

TEST(Reliability, NoCommandWritesOverOneOfItsInputs) {
  TempDir dir("delam-smoke-inputs");
  ASSERT_TRUE(
      run_delam({"coarse", "export-lammps", kSmoke, "-o", (dir / "deck").string()}).result.ok());
  const fs::path data = dir / "deck" / "sheet.data";
  const std::string before = read_text(data);
  fs::create_symlink(data, dir / "alias.data");
  write_text(dir / "scenario.toml", read_text(kSmoke));
  for (const fs::path& target : {data, dir / "alias.data", dir / "scenario.toml"}) {
    const CommandOutput r = run_delam({"coarse", "eval", (dir / "scenario.toml").string(), "--data",
                                       data.string(), "-o", target.string()});
    EXPECT_EQ(r.result.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("refusing to write over an input"), std::string::npos) << r.output;
  }
  EXPECT_EQ(read_text(data), before);
  EXPECT_EQ(read_text(dir / "scenario.toml"), read_text(kSmoke));
}

/// Every command that takes -o, with {out} for the output path.
std::vector<std::vector<std::string>> commands_with_output(const fs::path& run_dir) {
  return {
      {"coarse", "run", kSmoke, "--steps", "10", "-q", "-o", "{out}"},
      {"coarse", "export-lammps", kSmoke, "-o", "{out}"},
      {"atomistic", "generate", kInputs + "/atomistic-A-tiny.toml", "-o", "{out}"},
      {"measure", run_dir.string(), "--no-plots", "-q", "-o", "{out}"},
      {"compare", run_dir.string(), run_dir.string(), "--no-plots", "-q", "-o", "{out}"},
  };
}

std::vector<std::string> with_out(std::vector<std::string> args, const std::string& out) {
  for (auto& a : args)
    if (a == "{out}") a = out;
  return args;
}

TEST(Reliability, OutputPathsAreNormalisedOrRefusedBeforeAnyWork) {
  TempDir dir("delam-smoke-outpaths");
  const fs::path run_dir = dir / "source-run";
  ASSERT_TRUE(run_delam({"coarse", "run", kSmoke, "--steps", "3000", "-q", "-o", run_dir.string()})
                  .result.ok());
  int k = 0;
  for (const auto& command : commands_with_output(run_dir)) {
    const std::string name = fmt::format("{}-{}", command[0], k++);
    // -o DIR/: the same as -o DIR.
    const fs::path slash = dir / (name + "-slash");
    CommandOutput r = run_delam(with_out(command, slash.string() + "/"), dir.path());
    EXPECT_EQ(r.result.exit_code, 0) << name << ": " << r.output;
    EXPECT_TRUE(fs::is_directory(slash) && !fs::is_empty(slash)) << name;
    EXPECT_FALSE(fs::exists(slash / ".partial")) << name;
    EXPECT_FALSE(fs::exists(dir / (name + "-slash.partial"))) << name;
    // A dangling symbolic link: refused before any work, the link left alone.
    const fs::path link = dir / (name + "-link");
    fs::create_symlink(dir / (name + "-nowhere"), link);
    r = run_delam(with_out(command, link.string()), dir.path());
    EXPECT_EQ(r.result.exit_code, 1) << name << ": " << r.output;
    EXPECT_EQ(lines_of(r.output).size(), 1u) << name << ": " << r.output;
    EXPECT_NE(r.output.find("which does not exist"), std::string::npos) << name << ": " << r.output;
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_FALSE(fs::exists(dir / (name + "-nowhere")));
    EXPECT_FALSE(fs::exists(dir / (name + "-link.partial")));
    // -o "": refused, nothing written anywhere (not even the default runs/ directory).
    r = run_delam(with_out(command, ""), dir.path());
    EXPECT_EQ(r.result.exit_code, 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find("-o = \"\": empty output path"), std::string::npos)
        << name << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "runs")) << name;
  }
}

TEST(Reliability, ARunStoppedBySteps_SaysSoNotCriterionMet) {
  TempDir dir("delam-smoke-steps");
  for (const char* steps : {"0", "10"}) {
    const fs::path out = dir / fmt::format("s{}", steps);
    const CommandOutput r =
        run_delam({"coarse", "run", kSmoke, "-o", out.string(), "--steps", steps});
    ASSERT_TRUE(r.result.ok()) << r.output;
    const auto summary = read_json(out / "summary.json");
    EXPECT_EQ(summary["criterion"]["met"], false) << steps;
    EXPECT_EQ(summary["stopped_by"], "--steps") << steps;
    const auto manifest = read_json(out / "run.json");
    EXPECT_NE(
        manifest["message"].get<std::string>().find(fmt::format("stopped by --steps {}", steps)),
        std::string::npos)
        << manifest.dump();
    const auto lines = lines_of(r.output);
    ASSERT_FALSE(lines.empty());
    EXPECT_NE(lines.back().find(fmt::format("stopped by --steps {}", steps)), std::string::npos)
        << lines.back();
    EXPECT_EQ(lines.back().find("criterion met"), std::string::npos) << lines.back();
  }
  // A run to the criterion still says it met it.
  const CommandOutput r = run_delam({"coarse", "run", kSmoke, "-o", (dir / "full").string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_EQ(read_json(dir / "full" / "summary.json")["stopped_by"], "criterion");
  EXPECT_NE(lines_of(r.output).back().find("criterion met"), std::string::npos) << r.output;
}

struct Usage {
  std::vector<std::string> args;
  std::string expect;
};

TEST(Reliability, UsageErrorsAreOneLineExitTwoAndNameOptionValueAndRange) {
  TempDir dir("delam-smoke-usage");
  const std::string out = (dir / "out").string();
  const std::vector<Usage> cases{
      {{"coarse", "run", kSmoke, "-o", out, "--steps", "99999999999999999999"},
       "--steps = 99999999999999999999: out of range (allowed: 0 to 10^12 steps)"},
      {{"coarse", "run", kSmoke, "-o", out, "--steps", "-5"}, "--steps = -5: out of range"},
      {{"coarse", "run", kSmoke, "-o", out, "--steps", "1e3"}, "--steps = 1e3: not an integer"},
      {{"coarse", "run", kSmoke, "-o", out, "--threads", "0"},
       "--threads = 0: out of range (allowed: 1 to 1024 threads)"},
      {{"coarse", "run", kSmoke, "-o", out, "--fire-tolerance", "nan"},
       "--fire-tolerance = nan: not a finite number (allowed: above 0 and at most 1000 eV/A)"},
      {{"coarse", "run", kSmoke, "-o", out, "--fire-tolerance", "-1"},
       "--fire-tolerance = -1: out of range"},
      {{"coarse", "run", kSmoke, "-o", out, "--checkpoint-minutes", "nan"},
       "--checkpoint-minutes = nan: not a finite number"},
      {{"coarse", "run", kSmoke, "-o", out, "--checkpoint-minutes", "inf"},
       "--checkpoint-minutes = inf: not a finite number"},
      {{"coarse", "run", kSmoke, "-o", out, "--integrator", "warp"},
       "--integrator = warp: unknown name (allowed: damped|fast|fire)"},
      {{"coarse", "run", kSmoke, "-o", out, "--trajectory-every", "x"},
       "--trajectory-every = x: not an integer"},
      {{"measure", kSmoke, "-o", out, "--z-conformed", "nan"}, "--z-conformed = nan: not a finite"},
      {{"measure", kSmoke, "-o", out, "--profile-step", "-1"}, "--profile-step = -1: out of range"},
      {{"measure", kSmoke, "-o", out, "--grid-spacing", "0"}, "--grid-spacing = 0: out of range"},
      {{"atomistic", "run", dir.path().string(), "--np", "0"}, "--np = 0: out of range"},
      {{"coarse", "frobnicate"}, "subcommand"},
      {{"coarse", "eval", kSmoke}, "required"},
  };
  for (const Usage& c : cases) {
    const CommandOutput r = run_delam(c.args, dir.path());
    EXPECT_EQ(r.result.exit_code, 2) << r.output;
    const auto lines = lines_of(r.output);
    ASSERT_EQ(lines.size(), 1u) << r.output;
    EXPECT_EQ(lines[0].rfind("delam: error: ", 0), 0u) << lines[0];
    EXPECT_NE(lines[0].find(c.expect), std::string::npos) << lines[0] << "\n  lacks: " << c.expect;
    EXPECT_EQ(lines[0].find("179769"), std::string::npos) << lines[0];
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(Reliability, HelpShowsDefaultsUnitsAndIntegratorNamesAndVersionNamesLammps) {
  const CommandOutput help = run_delam({"coarse", "run", "--help"});
  ASSERT_TRUE(help.result.ok()) << help.output;
  EXPECT_NE(help.output.find("damped|fast|fire"), std::string::npos) << help.output;
  EXPECT_EQ(help.output.find("->"), std::string::npos) << help.output;
  for (const char* shown :
       {"--checkpoint-minutes FLOAT in 0..1e6 minutes (default: 5)",
        "--fire-tolerance FLOAT in >0..1000 eV/A (default: 1e-06)",
        "--steps INT in 0..10^12 steps (default: none: the criterion)",
        "--integrator damped|fast|fire (default: damped)", "--threads INT in 1..1024 threads"})
    EXPECT_NE(help.output.find(shown), std::string::npos) << shown << "\n" << help.output;
  const CommandOutput version = run_delam({"--version"});
  ASSERT_TRUE(version.result.ok()) << version.output;
  EXPECT_EQ(version.output.rfind("delam 0.", 0), 0u) << version.output;
  EXPECT_NE(version.output.find("(git "), std::string::npos) << version.output;
  EXPECT_NE(version.output.find("LAMMPS: /"), std::string::npos) << version.output;
  EXPECT_NE(version.output.find("Simulator"), std::string::npos) << version.output;
}

}  // namespace
}  // namespace delam::test
