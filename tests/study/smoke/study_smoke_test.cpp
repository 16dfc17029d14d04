// `delam study run` / `report` / `emit-slurm` end to end on a CG-only study
// (tests/study/smoke/tiny-cg.toml, 6 cases, seconds each): one uninterrupted run is shared by the
// assertions (SetUpTestSuite); a second run is killed with SIGKILL and resumed, and must end in the
// same manifest. A scalar step killed with its study continues from its checkpoint.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "delam/study/manifest.hpp"
#include "support.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;
using delam::test::read_text;
using delam::test::run_delam;

const fs::path kStudy = fs::path(DELAM_SOURCE_DIR) / "tests" / "study" / "smoke" / "tiny-cg.toml";

fs::path work_dir() {
  const char* d = std::getenv("DELAM_STUDY_TEST_DIR");
  return d ? fs::path(d) : fs::temp_directory_path() / "delam-study-smoke";
}

json manifest(const fs::path& dir) {
  return delam::study::read_study_manifest(dir / "manifest.json");
}

const json& case_named(const json& m, const std::string& name) {
  for (const json& c : m["cases"])
    if (c["name"] == name) return c;
  throw std::runtime_error("no case " + name);
}

class StudySmoke : public ::testing::Test {
 protected:
  static fs::path dir() { return work_dir() / "uninterrupted"; }
  static void SetUpTestSuite() {
    fs::remove_all(work_dir());
    fs::create_directories(work_dir());
    run_output() =
        run_delam({"study", "run", kStudy.string(), "-o", dir().string(), "--jobs", "2"});
  }
  static delam::test::CommandOutput& run_output() {
    static delam::test::CommandOutput out;
    return out;
  }
};

TEST_F(StudySmoke, EveryCaseRunsAndTheBadParameterCaseFailsWithItsReason) {
  ASSERT_TRUE(run_output().result.ok()) << run_output().output;
  const json m = manifest(dir());
  ASSERT_EQ(m["cases"].size(), 6u);
  for (const json& c : m["cases"]) {
    const std::string name = c["name"];
    if (name.rfind("layers10", 0) == 0) {
      EXPECT_EQ(c["status"], "failed") << name;
      const json& run = c["steps"][0];
      EXPECT_EQ(run["status"], "failed");
      EXPECT_NE(run["reason"].get<std::string>().find("coarse.mass"), std::string::npos)
          << run["reason"];
      EXPECT_EQ(c["steps"][1]["status"], "skipped");
      EXPECT_NE(run_output().output.find("FAILED " + name + "/coarse/run"), std::string::npos);
    } else {
      EXPECT_EQ(c["status"], "complete") << name;
      EXPECT_TRUE(fs::exists(dir() / "cases" / name / "coarse" / "final.dump"));
      EXPECT_TRUE(fs::exists(dir() / "cases" / name / "measure-coarse" / "height.png"));
    }
  }
  // Progress lines: cases done / running / failed and an ETA.
  EXPECT_TRUE(std::regex_search(
      run_output().output,
      std::regex("cases \\d+ done / \\d+ running / \\d+ failed of 6; steps \\d+/\\d+; .* ETA ")))
      << run_output().output;
}

TEST_F(StudySmoke, ManifestRecordsProvenanceAndExactCommands) {
  const json m = manifest(dir());
  EXPECT_EQ(m["format"], "delam-study");
  EXPECT_EQ(m["version"], 1);
  for (const char* k : {"delam_version", "git_revision", "host", "lammps_version"})
    EXPECT_FALSE(m["provenance"][k].get<std::string>().empty()) << k;
  EXPECT_EQ(m["study"]["sha256"].get<std::string>().size(), 64u);
  const json& c = case_named(m, "layers2-s4");
  EXPECT_EQ(c["scenario_sha256"].get<std::string>().size(), 64u);
  const json& run = c["steps"][0];
  EXPECT_EQ(run["command"][1], "coarse");
  EXPECT_EQ(run["command"][3], "cases/layers2-s4/scenario.toml");
  EXPECT_TRUE(run["wall_s"].is_number());
  EXPECT_EQ(m["invocations"][0]["command_line"][1], "study");
  // The case scenario is a complete scenario file that the scenario reader accepts.
  EXPECT_TRUE(
      run_delam({"scenario", "check", (dir() / "cases" / "layers2-s4" / "scenario.toml").string()})
          .result.ok());
  ASSERT_EQ(m["comparisons"].size(), 2u);
  EXPECT_EQ(m["comparisons"][0]["verdict"].is_string(), true);
}

TEST_F(StudySmoke, ReportRendersInChromiumAndJUnitListsEveryComparison) {
  const fs::path junit = work_dir() / "junit.xml";
  const auto r = run_delam({"report", dir().string(), "--junit", junit.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  const std::string html = read_text(dir() / "report" / "index.html");
  EXPECT_NE(html.find("study-center-height-coarse.png"), std::string::npos)
      << "the centre height / collapse figure";
  EXPECT_NE(html.find("class=\"failed\""), std::string::npos) << "the failed case in red";
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  const std::string xml = read_text(junit);
  EXPECT_NE(xml.find("tests=\"2\""), std::string::npos) << xml;
  const auto check = delam::test::run_command(
      {"/usr/bin/python3",
       (fs::path(DELAM_SOURCE_DIR) / "tests" / "study" / "smoke" / "check_report.py").string(),
       (dir() / "report").string(), (work_dir() / "report.png").string()});
  EXPECT_TRUE(check.result.ok()) << check.output;
}

TEST_F(StudySmoke, KilledStudyResumesWithoutRerunningFinishedSteps) {
  const fs::path d = work_dir() / "killed";
  const std::string delam_bin = DELAM_BINARY;
  std::vector<std::string> args = {delam_bin, "study", "run", kStudy.string(), "-o", d.string(),
                                   "--jobs",  "1",     "-q"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  // Kill it once the first case is complete and a later step is running.
  bool killed = false;
  for (int i = 0; i < 1200 && !killed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      const json m = manifest(d);
      int complete = 0, running = 0;
      for (const json& c : m["cases"])
        for (const json& s : c["steps"]) {
          complete += s["status"] == "complete";
          running += s["status"] == "running";
        }
      if (complete >= 2 && running >= 1) {
        ::kill(pid, SIGKILL);
        killed = true;
      }
    } catch (const std::exception&) {
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(killed) << "the study finished before it could be killed";
  ASSERT_TRUE(WIFSIGNALED(status));
  const json before = manifest(d);
  std::map<std::string, std::string> finished;  // step id -> its start time
  for (const json& c : before["cases"])
    for (const json& s : c["steps"])
      if (s["status"] == "complete") finished[s["id"]] = s["started"];
  ASSERT_FALSE(finished.empty());

  // Without --resume the directory is refused; a changed study file is refused for resume.
  EXPECT_FALSE(run_delam({"study", "run", kStudy.string(), "-o", d.string()}).result.ok());
  const fs::path changed = work_dir() / "tiny-cg-changed.toml";
  std::string text = read_text(kStudy);
  text.replace(text.find("sheet.layers = [1, 2, 10]"), 25, "sheet.layers = [1, 2, 5]");
  delam::test::write_text(changed, text);
  const auto refused = run_delam({"study", "run", changed.string(), "-o", d.string(), "--resume"});
  EXPECT_FALSE(refused.result.ok());
  EXPECT_NE(refused.output.find("the study file changed since the first run"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("now \"sheet.layers = [1, 2, 5]\""), std::string::npos)
      << refused.output;

  const auto resumed =
      run_delam({"study", "run", kStudy.string(), "-o", d.string(), "--resume", "--jobs", "2"});
  ASSERT_TRUE(resumed.result.ok()) << resumed.output;
  const json after = manifest(d);
  for (const json& c : after["cases"])
    for (const json& s : c["steps"])
      if (finished.count(s["id"])) {
        EXPECT_EQ(s["started"], finished[s["id"]]) << s["id"] << " was rerun";
      }
  EXPECT_EQ(after["invocations"].size(), 2u);
  // Equal to the uninterrupted run except for timings.
  EXPECT_EQ(delam::study::without_timings(after).dump(1),
            delam::study::without_timings(manifest(dir())).dump(1));
}

// A study of one scalar run of inputs/scalar-smoke.toml, written to dir/s.toml; returns the
// scalar scenario's path.
std::string write_scalar_only_study(const fs::path& dir) {
  const std::string scenario =
      (fs::path(DELAM_SOURCE_DIR) / "inputs" / "scalar-smoke.toml").string();
  delam::test::write_text(dir / "s.toml",
                          "schema = 1\nname = \"scalar-only\"\n"
                          "description = \"one scalar run\"\nsize = \"smoke\"\n"
                          "cluster_sized = false\nmodels = [\"scalar\"]\n"
                          "scenario = \"" +
                              scenario + "\"\n");
  return scenario;
}

// The pid of the first case's running step as the raw manifest of a running study records it,
// or 0 (not written yet, or no step running).
int running_step_pid(const fs::path& study_dir) {
  try {
    if (!fs::exists(study_dir / "manifest.json")) return 0;
    const json m = json::parse(read_text(study_dir / "manifest.json"));
    for (const json& st : m["cases"][0]["steps"])
      if (st["status"] == "running" && st.contains("pid")) return st["pid"];
  } catch (const std::exception&) {  // being written
  }
  return 0;
}

// A scalar step killed together with its study continues from its checkpoint on --resume (the
// runner passes --resume to `delam scalar run` when the step's .partial holds its scenario) and
// ends in the result of an uninterrupted run.
TEST(StudyScalarResume, AKilledScalarStepContinuesFromItsCheckpoint) {
  delam::test::TempDir tmp("delam-study-scalar-resume");
  const std::string scenario = write_scalar_only_study(tmp.path());
  const fs::path d = tmp / "out";
  const pid_t study = delam::test::spawn_quietly(
      {DELAM_BINARY, "study", "run", (tmp / "s.toml").string(), "-o", d.string(), "--jobs", "1"});
  const fs::path checkpoint = d / "cases/scalar-only/scalar.partial/checkpoint.json";
  int step_pid = 0, done = 0;
  for (int i = 0; i < 2400 && (done < 2 || step_pid == 0); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    try {
      if (fs::exists(checkpoint)) done = json::parse(read_text(checkpoint))["iterations"];
      if (step_pid == 0) step_pid = running_step_pid(d);
    } catch (const std::exception&) {  // not written yet
    }
  }
  ASSERT_GE(done, 2) << "no checkpoint of a second solve";
  ASSERT_GT(step_pid, 0);
  ::kill(study, SIGKILL);
  ::kill(-step_pid, SIGKILL);  // the step leads its own process group
  int status = 0;
  ::waitpid(study, &status, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(fs::exists(checkpoint));
  ASSERT_FALSE(fs::exists(d / "cases/scalar-only/scalar"));

  const auto resumed = run_delam({"study", "run", (tmp / "s.toml").string(), "-o", d.string(),
                                  "--jobs", "1", "--resume", "-q"});
  ASSERT_TRUE(resumed.result.ok()) << resumed.output;
  std::string log;
  for (const auto& f : fs::directory_iterator(d / "cases/scalar-only/logs"))
    log += read_text(f.path());
  EXPECT_NE(log.find("(--resume)"), std::string::npos) << log;
  EXPECT_NE(log.find("resuming"), std::string::npos) << log;
  const auto whole = run_delam({"scalar", "run", scenario, "-o", (tmp / "whole").string(), "-q"});
  ASSERT_TRUE(whole.result.ok()) << whole.output;
  EXPECT_EQ(read_text(d / "cases/scalar-only/scalar/final.dump"),
            read_text(tmp / "whole/final.dump"));
  const json summary = json::parse(read_text(d / "cases/scalar-only/scalar/summary.json"));
  EXPECT_EQ(summary["resumed"], true);
}

TEST_F(StudySmoke, EmitSlurmWritesAnArrayOfOneTaskPerCaseAndADependentCollect) {
  const fs::path out = work_dir() / "slurm";
  fs::remove_all(out);
  const auto r =
      run_delam({"study", "emit-slurm", kStudy.string(), "-o", out.string(), "--partition",
                 "compute", "--account", "grp1", "--time", "01:00:00", "--threads", "4"});
  ASSERT_TRUE(r.result.ok()) << r.output;
  for (const char* f : {"run-cases.sbatch", "collect.sbatch", "submit.sh"}) {
    const auto syntax = delam::test::run_command({"bash", "-n", (out / f).string()});
    EXPECT_TRUE(syntax.result.ok()) << f << ": " << syntax.output;
  }
  const std::string array = read_text(out / "run-cases.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=0-5\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --partition=compute\n"), std::string::npos);
  EXPECT_NE(array.find("#SBATCH --account=grp1\n"), std::string::npos);
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=4\n"), std::string::npos);
  EXPECT_NE(array.find("--resume --case \"$case_name\""), std::string::npos);
  const std::string collect = read_text(out / "collect.sbatch");
  EXPECT_NE(collect.find("--comparisons-only"), std::string::npos);
  EXPECT_NE(collect.find(" report "), std::string::npos);
  const std::string submit = read_text(out / "submit.sh");
  // afterany on every array submitted (one per time limit): ":<job>" per array in $deps.
  EXPECT_NE(submit.find("--dependency=afterany\"$deps\""), std::string::npos) << submit;
  EXPECT_NE(submit.find("deps=\"$deps:$job\""), std::string::npos);
  EXPECT_NE(submit.find("--array=\"${by_time[$t]}\""), std::string::npos);
  // Resubmission submits only the cases that are not complete: for the finished study, the two
  // failed layers10 cases (indices 4 and 5 in expansion order).
  const auto idx = run_delam({"study", "status", dir().string(), "--array-indices"});
  ASSERT_TRUE(idx.result.ok()) << idx.output;
  EXPECT_EQ(idx.output, "4,5\n");
  // An array task runs one case on its own (and merges into the shared manifest).
  const fs::path d = work_dir() / "array";
  ASSERT_TRUE(
      run_delam({"study", "run", kStudy.string(), "-o", d.string(), "--plan-only"}).result.ok());
  ASSERT_TRUE(run_delam({"study", "run", kStudy.string(), "-o", d.string(), "--resume", "--case",
                         "layers1-s4"})
                  .result.ok());
  const json m = manifest(d);
  EXPECT_EQ(case_named(m, "layers1-s4")["status"], "complete");
  EXPECT_EQ(case_named(m, "layers1-s3")["status"], "pending");
  EXPECT_EQ(run_delam({"study", "status", d.string(), "--array-indices"}).output, "0,2,3,4,5\n");
}

}  // namespace

// SIGTERM to a study whose running step takes more than a second to end (here: the step is
// stopped, so it cannot end before SIGCONT) must still end the study with its manifest written.
// Found on 2026-12-25: the scheduling loop, seeing the signal, stopped waiting on its condition
// variable and spun holding the lock the step's worker needs to record the step, so a coarse run
// that took a while to write its checkpoint kept the study alive (100 % CPU) until SIGKILL.
// The pid of the first case's running step once the study has recorded it (up to 12 s), or 0.
int wait_for_running_step_pid(const fs::path& study_dir) {
  int step_pid = 0;
  for (int i = 0; i < 2400 && step_pid == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    step_pid = running_step_pid(study_dir);
  }
  return step_pid;
}

// Waits up to 30 s for `study` to exit and returns its pid with its wait status in `status`;
// 0 when it did not exit, after killing it and its step's process group (what the test started).
pid_t wait_for_study_end(pid_t study, int step_pid, int& status) {
  pid_t ended = 0;
  for (int i = 0; i < 300 && ended == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ended = ::waitpid(study, &status, WNOHANG);
  }
  if (ended == 0) {
    ::kill(study, SIGKILL);
    ::kill(-step_pid, SIGKILL);
    ::waitpid(study, &status, 0);
  }
  return ended;
}

TEST(StudySignal, SigtermWhileAStepIsStillEndingWritesTheManifestAndExits) {
  delam::test::TempDir tmp("delam-study-sigterm");
  write_scalar_only_study(tmp.path());
  const fs::path d = tmp / "out";
  const pid_t study = delam::test::spawn_quietly(
      {DELAM_BINARY, "study", "run", (tmp / "s.toml").string(), "-o", d.string(), "--jobs", "1"});
  const int step_pid = wait_for_running_step_pid(d);
  ASSERT_GT(step_pid, 0);
  ::kill(-step_pid, SIGSTOP);  // the step cannot act on the study's SIGTERM until SIGCONT
  ::kill(study, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // past the 1 s wait
  ::kill(-step_pid, SIGCONT);
  int status = 0;
  const pid_t ended = wait_for_study_end(study, step_pid, status);
  ASSERT_EQ(ended, study) << "the study did not exit within 30 s of the step's end";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  const json m = json::parse(read_text(d / "manifest.json"));
  EXPECT_NE(m["cases"][0]["steps"][0]["status"], "running") << m["cases"][0]["steps"][0].dump();
}

// A SIGTERM ends what runs ("failed", naming the signal) and leaves what it prevented pending:
// the not-started case is "pending", not "failed", its steps say why, and --resume runs it to
// the end (before, every not-started step was "skipped" and its case "failed").
TEST(StudySignal, SigtermLeavesTheCasesItPreventedPendingAndResumeRunsThem) {
  delam::test::TempDir tmp("delam-study-sigterm-pending");
  const std::string scenario =
      (fs::path(DELAM_SOURCE_DIR) / "inputs" / "scalar-smoke.toml").string();
  delam::test::write_text(tmp / "s.toml",
                          "schema = 1\nname = \"scalar-two\"\ndescription = \"two scalar runs\"\n"
                          "size = \"smoke\"\ncluster_sized = false\nmodels = [\"scalar\"]\n"
                          "scenario = \"" +
                              scenario + "\"\n[axes]\nscalar.z_star_nm = [0.5, 0.25]\n");
  const fs::path d = tmp / "out";
  const pid_t study = delam::test::spawn_quietly(
      {DELAM_BINARY, "study", "run", (tmp / "s.toml").string(), "-o", d.string(), "--jobs", "1"});
  const int step_pid = wait_for_running_step_pid(d);
  ASSERT_GT(step_pid, 0);
  ::kill(study, SIGTERM);
  int status = 0;
  const pid_t ended = wait_for_study_end(study, step_pid, status);
  ASSERT_EQ(ended, study) << "the study did not exit within 30 s";
  const json m = json::parse(read_text(d / "manifest.json"));
  ASSERT_EQ(m["cases"].size(), 2u);
  const json& ended_case = m["cases"][0];
  EXPECT_EQ(ended_case["steps"][0]["status"], "failed") << ended_case.dump();
  EXPECT_NE(ended_case["steps"][0]["reason"].get<std::string>().find("SIGTERM"), std::string::npos);
  const json& prevented = m["cases"][1];
  EXPECT_EQ(prevented["status"], "pending") << prevented.dump();
  for (const json& s : prevented["steps"]) {
    EXPECT_EQ(s["status"], "pending") << s.dump();
    EXPECT_NE(s["reason"].get<std::string>().find("not started: the study was ended by SIGTERM"),
              std::string::npos)
        << s.dump();
  }
  // --resume runs both cases to the end.
  const auto r =
      run_delam({"study", "run", (tmp / "s.toml").string(), "-o", d.string(), "--resume"});
  EXPECT_TRUE(r.result.ok()) << r.output;
  const json after = json::parse(read_text(d / "manifest.json"));
  for (const json& c : after["cases"]) EXPECT_EQ(c["status"], "complete") << c.dump();
}
