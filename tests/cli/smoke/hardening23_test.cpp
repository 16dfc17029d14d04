// Issue 23 end to end through the CLI, one test per class: no command writes over its inputs or
// into a study it reads (--junit), `report` replaces only its own earlier report, paths read from
// run and study directories stay inside them, --resume signals only processes the study started
// and can identify, a refusal before the work leaves a deck as it was, crashes and unbounded work
// on hostile numbers become one-line refusals, and nonsense is refused instead of looking like a
// result.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kInputs = std::string(DELAM_SOURCE_DIR) + "/inputs";
const std::string kSmoke = kInputs + "/smoke-two-particles.toml";
const std::string kTinyStudy = std::string(DELAM_SOURCE_DIR) + "/tests/study/smoke/tiny-cg.toml";

/// The delam under test: $DELAM_H23_BINARY when set (to run these tests against another build,
/// e.g. main's, and see them fail there), else the one built with the tests.
std::string binary() {
  const char* other = std::getenv("DELAM_H23_BINARY");
  return other && *other ? other : DELAM_BINARY;
}

CommandOutput delam(std::vector<std::string> args, const fs::path& dir = {}) {
  args.insert(args.begin(), binary());
  return run_command(args, dir);
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

void write_json(const fs::path& file, const json& j) { write_text(file, j.dump(2) + "\n"); }

int line_count(const std::string& text) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

/// A study directory with its manifest and nothing run (`study run --plan-only`).
fs::path planned_study(const TempDir& dir, const std::string& name = "study") {
  const fs::path out = dir / name;
  const CommandOutput r = delam({"study", "run", kTinyStudy, "-o", out.string(), "--plan-only"});
  EXPECT_TRUE(r.result.ok()) << r.output;
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  return out;
}

/// One-line refusal with exit status 1 whose text holds `what`.
void expect_refused(const CommandOutput& r, const std::string& what, int exit_code = 1) {
  EXPECT_EQ(r.result.exit_code, exit_code) << r.output;
  EXPECT_EQ(line_count(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("delam: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos)
      << "expected \"" << what << "\" in: " << r.output;
}

// ---- Section 1: data loss, reading or acting outside the inputs ----

TEST(Hardening23, JunitNeverWritesOverAStudyOrItsInputsAndIsCheckedBeforeTheWork) {
  TempDir dir("delam-h23-junit");
  const fs::path study = planned_study(dir);
  const std::string manifest = read_text(study / "manifest.json");
  // Over the study's manifest, into the study directory, a directory, a missing folder.
  for (const auto& [junit, why] : std::vector<std::pair<std::string, std::string>>{
           {(study / "manifest.json").string(), "lies inside the input study directory"},
           {(study / "new.xml").string(), "lies inside the input study directory"},
           {dir.path().string(), "is a directory"},
           {(dir / "no-such-folder" / "j.xml").string(), "does not exist"}}) {
    const CommandOutput r = delam({"report", study.string(), "--no-plots", "--junit", junit});
    expect_refused(r, why);
    EXPECT_NE(r.output.find("--junit"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(study / "report")) << junit << ": the report was written anyway";
  }
  EXPECT_EQ(read_text(study / "manifest.json"), manifest);
  // validate: the study file itself, or a file in the study directory it is about to write,
  // refused before the study runs (no study directory made).
  write_text(dir / "s.toml", read_text(kTinyStudy));
  for (const std::string& junit :
       {(dir / "s.toml").string(), (dir / "v" / "manifest.json").string()}) {
    const CommandOutput r = delam(
        {"validate", (dir / "s.toml").string(), "-o", (dir / "v").string(), "--junit", junit});
    expect_refused(r, "--junit");
    EXPECT_FALSE(fs::exists(dir / "v")) << junit;
  }
  EXPECT_EQ(read_text(dir / "s.toml"), read_text(kTinyStudy));
  // A JUnit file beside the study is written.
  const CommandOutput ok =
      delam({"report", study.string(), "--no-plots", "--junit", (dir / "junit.xml").string()});
  EXPECT_TRUE(ok.result.ok()) << ok.output;
  EXPECT_NE(read_text(dir / "junit.xml").find("<testsuite name=\"tiny-cg\""), std::string::npos);
}

TEST(Hardening23, ReportReplacesOnlyAReportDelamWroteAndNeverDeletesAUsersDirectory) {
  TempDir dir("delam-h23-report");
  const fs::path study = planned_study(dir);
  // A user's DIR/report.old survives every report.
  fs::create_directories(study / "report.old");
  write_text(study / "report.old" / "notes.txt", "mine");
  ASSERT_TRUE(delam({"report", study.string(), "--no-plots"}).result.ok());
  ASSERT_TRUE(delam({"report", study.string(), "--no-plots"}).result.ok());  // replaces its own
  EXPECT_EQ(read_text(study / "report.old" / "notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(study / "report" / "index.html"));
  for (const auto& e : fs::directory_iterator(study))
    EXPECT_EQ(e.path().filename().string().rfind(".report.replaced", 0), std::string::npos)
        << e.path();
  // A file a user put into DIR/report makes it not delam's alone: refused, nothing removed.
  write_text(study / "report" / "my-notes.txt", "mine too");
  const std::string index = read_text(study / "report" / "index.html");
  expect_refused(delam({"report", study.string(), "--no-plots"}),
                 "is not (only) a report delam wrote");
  EXPECT_EQ(read_text(study / "report" / "my-notes.txt"), "mine too");
  EXPECT_EQ(read_text(study / "report" / "index.html"), index);
  // A user's own directory named report: the same.
  fs::remove_all(study / "report");
  fs::create_directories(study / "report");
  write_text(study / "report" / "index.html", "<p>my page</p>");
  expect_refused(delam({"report", study.string(), "--no-plots"}),
                 "is not (only) a report delam wrote");
  EXPECT_EQ(read_text(study / "report" / "index.html"), "<p>my page</p>");
  EXPECT_FALSE(fs::exists(study / "report.new"));
}

TEST(Hardening23, PathsReadFromRunAndStudyDirectoriesStayInside) {
  TempDir dir("delam-h23-confined");
  // coarse snapshot: run.json "scenario" outside the run directory.
  write_text(dir / "x.toml", read_text(kSmoke));
  fs::create_directories(dir / "run");
  for (const std::string& scenario :
       std::vector<std::string>{"../x.toml", (dir / "x.toml").string(), "../../etc/passwd"}) {
    write_json(dir / "run" / "run.json", {{"format", "delam-run"},
                                          {"version", 1},
                                          {"model", "coarse"},
                                          {"scenario", scenario},
                                          {"outputs", json::object()},
                                          {"status", "failed"},
                                          {"message", "x"}});
    const CommandOutput r =
        delam({"coarse", "snapshot", (dir / "run").string(), "-o", (dir / "snap").string()});
    expect_refused(r, "run.json: scenario = " + scenario + ": ");
    EXPECT_FALSE(fs::exists(dir / "snap"));
  }
  // report: a manifest whose properties output, case name or comparison id leaves the study.
  const fs::path study = planned_study(dir);
  const json original = read_json(study / "manifest.json");
  fs::create_directories(dir / "outside");
  write_text(dir / "outside" / "properties.json",
             R"({"format": "delam-properties", "version": 1, "models": {}})");
  write_text(dir / "outside" / "elastic.png", "not the study's");
  struct Tamper {
    std::string key, why;
    std::function<void(json&)> apply;
  };
  const std::vector<Tamper> tampers{
      {"cases[0].properties.output = ../outside", "leaves the study directory",
       [](json& m) {
         m["cases"][0]["properties"] = {{"output", "../outside"}};
       }},
      {"cases[0].name = ..", "names no directory below cases/",
       [](json& m) { m["cases"][0]["name"] = ".."; }},
      {"comparisons[0].id = ../../x", "names no directory below comparisons/",
       [](json& m) { m["comparisons"][0]["id"] = "../../x"; }},
  };
  for (const Tamper& t : tampers) {
    json m = original;
    t.apply(m);
    write_json(study / "manifest.json", m);
    const CommandOutput r = delam({"report", study.string(), "--no-plots"});
    expect_refused(r, t.key);
    EXPECT_NE(r.output.find(t.why), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(study / "report"));
  }
}

/// A process that looks like a study step to a name check: its argv[0] is the delam binary, it
/// leads its own process group. The caller kills and reaps it.
pid_t lookalike_process() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const std::string self = binary();
    const char* argv[] = {self.c_str(), "60", nullptr};
    ::execv("/bin/sleep", const_cast<char* const*>(argv));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

std::string start_ticks(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string stat;
  std::getline(in, stat);
  std::istringstream fields(stat.substr(stat.rfind(')') + 1));
  std::string f;
  for (int k = 3; k <= 22; ++k) fields >> f;
  return f;
}

bool alive(pid_t pid) {
  int status = 0;
  return ::waitpid(pid, &status, WNOHANG) == 0;
}

TEST(Hardening23, ResumeNeverSignalsAProcessItCannotIdentifyAsItsOwn) {
  TempDir dir("delam-h23-resume");
  const fs::path study = planned_study(dir);
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  const pid_t victim = lookalike_process();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // exec done: /proc shows sleep
  ASSERT_TRUE(alive(victim));
  const json original = read_json(study / "manifest.json");
  // A stale manifest (a pid and the host, as today's manifests record them), then a tampered one
  // that copies the process' real start time but cannot know the step's identity token.
  for (int variant = 0; variant < 2; ++variant) {
    json m = original;
    json& step = m["comparisons"][0]["step"];
    step["status"] = "running";
    step["pid"] = victim;
    step["host"] = host;
    if (variant == 1) {
      step["pid_start_ticks"] = std::stoull(start_ticks(victim));
      step["pid_identity"] = "guessed";
    }
    write_json(study / "manifest.json", m);
    const CommandOutput r = delam(
        {"study", "run", kTinyStudy, "-o", study.string(), "--resume", "--comparisons-only", "-q"});
    EXPECT_EQ(r.output.find("ended"), std::string::npos) << r.output;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_TRUE(alive(victim)) << "variant " << variant << ": the study signalled pid " << victim
                               << " it did not start: " << r.output;
    // The pid is forgotten either way.
    EXPECT_FALSE(read_json(study / "manifest.json")["comparisons"][0]["step"].contains("pid"));
  }
  ::kill(victim, SIGKILL);
  int status = 0;
  ::waitpid(victim, &status, 0);
}

TEST(Hardening23, AtomisticRunRefusedBeforeTheWorkLeavesTheDeckAsItWas) {
  TempDir dir("delam-h23-deck");
  const fs::path deck = dir / "deck";
  ASSERT_TRUE(
      delam({"atomistic", "generate", kInputs + "/atomistic-A-tiny.toml", "-o", deck.string()})
          .result.ok());
  const std::string before = read_text(deck / "run.json");
  expect_refused(delam({"atomistic", "run", deck.string(), "--lmp", "/no/such/lmp"}),
                 "--lmp = /no/such/lmp: LAMMPS executable not found");
  EXPECT_EQ(read_text(deck / "run.json"), before);
  expect_refused(delam({"atomistic", "run", deck.string(), "--np", "2", "--mpirun",
                        "/no/such/mpirun", "--lmp", "/bin/true"}),
                 "--mpirun = /no/such/mpirun: MPI launcher not found");
  EXPECT_EQ(read_text(deck / "run.json"), before);
}

// ---- Section 3: crashes ----

TEST(Hardening23, FvkNonFiniteOrHugeNumbersAreUsageErrorsNotCrashes) {
  TempDir dir("delam-h23-fvk");
  const fs::path out = dir / "fvk";
  for (const auto& [option, value] :
       std::vector<std::pair<std::string, std::string>>{{"--map-half-width-nm", "nan"},
                                                        {"--map-half-width-nm", "1e300"},
                                                        {"--width-nm", "inf"},
                                                        {"--amplitude-nm", "nan"},
                                                        {"--youngs-modulus-gpa", "inf"},
                                                        {"--extent-nm", "0"},
                                                        {"--slice-step-A", "1e-300"},
                                                        {"--grid", "100000"}}) {
    const CommandOutput r = delam({"fvk", "-o", out.string(), "--no-plots", "-q", option, value});
    expect_refused(r, option + " = " + value, 2);
    EXPECT_EQ(r.result.term_signal, 0) << option << " " << value;
    EXPECT_FALSE(fs::exists(out)) << option << " " << value;
    EXPECT_FALSE(fs::exists(dir / "fvk.partial")) << option << " " << value;
  }
}

// ---- Section 2: unbounded work and memory ----

TEST(Hardening23, WorkThatCannotFitInMemoryIsRefusedWithTheNumbersBeforeAllocating) {
  TempDir dir("delam-h23-memory");
  // A budget of 1 GiB: the 16384^2 FvK grid (~20 GiB) is refused before any allocation.
  ::setenv("DELAM_MEMORY_LIMIT_BYTES", "1073741824", 1);
  const auto t0 = std::chrono::steady_clock::now();
  const CommandOutput r = delam({"fvk", "-o", (dir / "fvk").string(), "--no-plots", "-q", "--grid",
                                 "16384", "--extent-nm", "4096"});
  ::unsetenv("DELAM_MEMORY_LIMIT_BYTES");
  expect_refused(r, "--grid = 16384: needs about 20 GiB");
  EXPECT_NE(r.output.find("more than the 1 GiB delam may use"), std::string::npos) << r.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_FALSE(fs::exists(dir / "fvk.partial"));
  // A coarse sheet of ~1.7 million particles (~2.3 GiB) under the same budget: refused before
  // the lattice is built.
  std::string big = read_text(kSmoke);
  big.replace(big.find("size_nm = [12.0, 12.0]"), 22, "size_nm = [600.0, 600.0]");
  write_text(dir / "big.toml", big);
  ::setenv("DELAM_MEMORY_LIMIT_BYTES", "1073741824", 1);
  const CommandOutput c = delam({"coarse", "run", (dir / "big.toml").string(), "-q", "--steps", "1",
                                 "-o", (dir / "big").string()});
  ::unsetenv("DELAM_MEMORY_LIMIT_BYTES");
  expect_refused(c, "coarse.lattice = ");
  EXPECT_NE(c.output.find("particles of the 600 x 600 nm sheet"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(dir / "big.partial"));
  // scalar.lattice_nm = 1e-9: refused by its site count (it wrapped through int into "singular").
  std::string fine = read_text(kInputs + "/scalar-smoke.toml");
  fine.replace(fine.find("[scalar]"), 8, "[scalar]\nlattice_nm = 1e-9");
  write_text(dir / "fine.toml", fine);
  const CommandOutput sc =
      delam({"scalar", "run", (dir / "fine.toml").string(), "-o", (dir / "fine").string()});
  expect_refused(sc, "scalar.lattice_nm = 1e-09: gives 2147483647 x 2147483647");
  EXPECT_EQ(sc.output.find("singular"), std::string::npos) << sc.output;
}

TEST(Hardening23, AStudyOfTooManyCasesIsRefusedBeforeItIsExpanded) {
  TempDir dir("delam-h23-cases");
  // 1000^3 = 10^9 cases: counted, not expanded.
  std::string values;
  for (int k = 0; k < 1000; ++k) values += fmt::format("{}{}", k ? ", " : "", 1.0 + k * 1e-3);
  std::string study = read_text(kTinyStudy);
  study = study.substr(0, study.find("[axes]"));
  study += fmt::format(
      "[axes]\n\"particles[0].diameter_nm\" = [{0}]\n\"particles[1].diameter_nm\" = [{0}]\n"
      "\"sheet.size_nm\" = {{ values = [{1}], labels = [{2}] }}\n",
      values,
      [] {
        std::string v;
        for (int k = 0; k < 1000; ++k) v += fmt::format("{}[8.0, {}]", k ? ", " : "", 8.0 + k);
        return v;
      }(),
      [] {
        std::string v;
        for (int k = 0; k < 1000; ++k) v += fmt::format("{}\"w{}\"", k ? ", " : "", k);
        return v;
      }());
  write_text(dir / "huge.toml", study);
  const auto t0 = std::chrono::steady_clock::now();
  const CommandOutput r = delam({"study", "check", (dir / "huge.toml").string()});
  expect_refused(r, "a study expands into at most 10000 cases");
  EXPECT_NE(r.output.find("axes = more than 10000 case(s)"), std::string::npos) << r.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

TEST(Hardening23, EveryInputReadWholeIsCheckedAndCappedDevZeroIncluded) {
  TempDir dir("delam-h23-devzero");
  const auto quick = [](const CommandOutput& r, const std::string& what,
                        std::chrono::steady_clock::time_point t0) {
    expect_refused(r, what);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  };
  auto t0 = std::chrono::steady_clock::now();
  // The study file, a base scenario, a properties file.
  quick(delam({"study", "check", "/dev/zero"}), "/dev/zero: is a device", t0);
  std::string study = read_text(kTinyStudy);
  study = "scenario = \"/dev/zero\"\n" + study.substr(0, study.find("[scenario]")) +
          study.substr(study.find("[axes]"));
  write_text(dir / "base.toml", study);
  t0 = std::chrono::steady_clock::now();
  quick(delam({"study", "check", (dir / "base.toml").string()}), "/dev/zero: is a device", t0);
  t0 = std::chrono::steady_clock::now();
  quick(delam({"calibrate", kSmoke, "--to", "A", "--properties", "/dev/zero", "-o",
               (dir / "cal.toml").string()}),
        "/dev/zero: is a device", t0);
  // A study directory whose manifest is /dev/zero; a manifest input that is /dev/zero.
  const fs::path planned = planned_study(dir);
  const json m = read_json(planned / "manifest.json");
  fs::remove(planned / "manifest.json");
  fs::create_symlink("/dev/zero", planned / "manifest.json");
  t0 = std::chrono::steady_clock::now();
  quick(delam({"report", planned.string(), "--no-plots"}), "is a device", t0);
  fs::remove(planned / "manifest.json");
  json tampered = m;
  tampered["inputs"] = json::array({{{"path", "/dev/zero"}, {"sha256", "0"}}});
  write_json(planned / "manifest.json", tampered);
  t0 = std::chrono::steady_clock::now();
  quick(delam({"study", "run", kTinyStudy, "-o", planned.string(), "--resume", "-q",
               "--comparisons-only"}),
        "/dev/zero: is a device", t0);
}

TEST(Hardening23, CalibrationTargetsThatAreZeroOrNonFiniteAreRefused) {
  TempDir dir("delam-h23-calibrate");
  const auto target = [](double e2d, double kappa, double h0) {
    return json{
        {"format", "delam-properties"},
        {"version", 1},
        {"models",
         {{"A",
           {{"elastic", {{"E2D_eV_per_A2", e2d}, {"poisson_xy", 0.361}, {"C11_eV_per_A2", 20.0}}},
            {"bending", {{"kappa_eV", kappa}}},
            {"adhesion",
             {{"work_of_adhesion_eV_per_A2", 0.0158},
              {"equilibrium_height_A", h0},
              {"range_A", 0.72}}}}}}}};
  };
  for (const auto& [p, key] : std::vector<std::pair<json, std::string>>{
           {target(17.4, 0.968, 0.0), "adhesion.equilibrium_height_A = 0"},
           {target(0.0, 0.0, 1.12), "elastic.E2D_eV_per_A2 = 0"},
           {target(17.4, 0.0, 1.12), "bending.kappa_eV = 0"},
           {target(-3.0, 0.968, 1.12), "elastic.E2D_eV_per_A2 = -3"}}) {
    write_json(dir / "p.json", p);
    const auto t0 = std::chrono::steady_clock::now();
    const CommandOutput r = delam({"calibrate", kSmoke, "--to", "A", "--properties",
                                   (dir / "p.json").string(), "-o", (dir / "c.toml").string()});
    expect_refused(r, key);
    EXPECT_NE(r.output.find("a calibration target must be a finite number"), std::string::npos)
        << r.output;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
    EXPECT_FALSE(fs::exists(dir / "c.toml"));
  }
}

// ---- Section 4: nonsense must not look like a result ----

TEST(Hardening23, NonsenseOptionsAndNamesAreRefusedNotTurnedIntoResults) {
  TempDir dir("delam-h23-nonsense");
  // A case named ".." (a string axis value) would be the study's parent directory.
  std::string study = read_text(kTinyStudy);
  study = study.substr(0, study.find("[axes]")) + "[axes]\nsheet.boundary = [\"open\", \"..\"]\n";
  write_text(dir / "dots.toml", study);
  expect_refused(delam({"study", "check", (dir / "dots.toml").string()}),
                 "the case name \"..\" would start with '.'");
  // --threads 5000 and friends: one short usage line, exit 2.
  for (const auto& [option, value] :
       std::vector<std::pair<std::string, std::string>>{{"--threads", "5000"},
                                                        {"--threads", "0"},
                                                        {"--jobs", "0"},
                                                        {"--cores", "0"},
                                                        {"--np", "0"}}) {
    const CommandOutput r =
        delam({"study", "run", kTinyStudy, "-o", (dir / "s").string(), option, value});
    expect_refused(r, option + " = " + value + ": out of range", 2);
    EXPECT_LT(r.output.size(), 200u) << r.output;
    EXPECT_FALSE(fs::exists(dir / "s"));
  }
  // emit-slurm's --np and --threads: refused in one short usage line too.
  for (const auto& [option, value] : std::vector<std::pair<std::string, std::string>>{
           {"--threads", "100000"}, {"--threads", "0"}, {"--np", "0"}}) {
    const CommandOutput r =
        delam({"study", "emit-slurm", kTinyStudy, "-o", (dir / "slurm").string(), option, value});
    // emit-slurm's bounds are the Slurm values' own (common/slurm_syntax): "must be 1 to N".
    expect_refused(r, option + " = " + value + ": must be 1 to", 2);
    EXPECT_LT(r.output.size(), 200u) << r.output;
    EXPECT_FALSE(fs::exists(dir / "slurm"));
  }
  // properties --models "" / ",,,": no table of no model.
  for (const std::string& models : {"", ",,,"}) {
    const CommandOutput r = delam(
        {"properties", kSmoke, "-o", (dir / "p").string(), "--models", models, "--no-plots", "-q"});
    expect_refused(r, "--models");
    EXPECT_FALSE(fs::exists(dir / "p"));
  }
}

TEST(Hardening23, StudyCheckRefusesWhatEveryStepWouldRefuse) {
  TempDir dir("delam-h23-check");
  const std::string base = read_text(kTinyStudy);
  // A comparison across a particle-position axis: compare measures both cases on the reference
  // case's scenario, so it could only ever be NOT RUN.
  std::string across = base;
  across.replace(across.find("across = \"sheet.layers\""), 23,
                 "across = \"particles[1].center_nm\"");
  across.replace(across.find("values = [1, 2]"), 15, "values = [[1.5, 0.0], [2.5, 0.0]]");
  write_text(dir / "across.toml", across);
  expect_refused(delam({"study", "check", (dir / "across.toml").string()}),
                 "cases that differ in their nanoparticles cannot be compared");
  // [measure] grid_spacing_A = 1e-6: every measure step would refuse it.
  std::string fine = base;
  fine.replace(fine.find("[axes]"), 6, "[measure]\ngrid_spacing_A = 1e-6\n\n[axes]");
  write_text(dir / "fine.toml", fine);
  const CommandOutput f = delam({"study", "check", (dir / "fine.toml").string()});
  expect_refused(f, "must be a finite spacing from 0.05 to 1e4 A");
  EXPECT_NE(f.output.find("grid_spacing_A = 1e-"), std::string::npos) << f.output;
  // An axis index beyond any scenario: named, not "stoul".
  std::string index = base;
  index.replace(index.find("\"particles[1].center_nm\""), 24,
                "\"particles[99999999999999999999].center_nm\"");
  write_text(dir / "index.toml", index);
  const CommandOutput r = delam({"study", "check", (dir / "index.toml").string()});
  expect_refused(r, "not a scenario key path");
  EXPECT_EQ(r.output.find("stoul"), std::string::npos) << r.output;
}

TEST(Hardening23, RunStatusesAndSnapshotRecordsAreCheckedNotTrusted) {
  TempDir dir("delam-h23-status");
  const fs::path run = dir / "run";
  ASSERT_TRUE(
      delam({"coarse", "run", kSmoke, "--steps", "10", "-q", "-o", run.string()}).result.ok());
  json m = read_json(run / "run.json");
  m["status"] = "bogus";
  write_json(run / "run.json", m);
  expect_refused(delam({"measure", run.string(), "--no-plots", "-q", "-o", (dir / "m").string()}),
                 "run.json: status = bogus: unknown run status");
  EXPECT_FALSE(fs::exists(dir / "m"));
  // A killed run without its checkpoint, its scenario swapped for one of the same lattice and
  // flat start (another edge band): the record cannot be shown to be this scenario's.
  const fs::path killed = dir / "killed", partial = dir / "killed.partial";
  const pid_t pid = spawn_quietly({binary(), "coarse", "run", kSmoke, "-o", killed.string(),
                                   "--steps", "2000000", "--checkpoint-steps", "10000", "-q"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(partial / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(partial / "trajectory.record"));
  fs::remove(partial / "checkpoint.bin");
  std::string swapped = read_text(partial / "scenario.toml");
  swapped.replace(swapped.find("edge_band_nm = 2.0"), 18, "edge_band_nm = 3.0");
  write_text(partial / "scenario.toml", swapped);
  expect_refused(delam({"coarse", "snapshot", partial.string(), "-o", (dir / "snap").string()}),
                 "no checkpoint.bin beside it, so it cannot be shown to fit");
  EXPECT_FALSE(fs::exists(dir / "snap"));
}

// ---- Section 5: messages ----

TEST(Hardening23, CorruptStudyFilesGiveOneLineNotATracebackOrALibraryMessage) {
  TempDir dir("delam-h23-corrupt");
  const fs::path study = planned_study(dir);
  const json m = read_json(study / "manifest.json");
  const std::string name = m["cases"][0]["name"];
  fs::create_directories(study / "cases" / name / "measure-coarse");
  write_text(study / "cases" / name / "measure-coarse" / "metrics.json", "{ corrupt");
  const CommandOutput r = delam({"report", study.string()});
  EXPECT_TRUE(r.result.ok()) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
  EXPECT_NE(read_text(study / "report" / "index.html").find("not readable as JSON"),
            std::string::npos);
  // calibrate --properties DIR: not basic_filebuf::underflow.
  fs::create_directories(dir / "props");
  const CommandOutput c = delam({"calibrate", kSmoke, "--to", "A", "--properties",
                                 (dir / "props").string(), "-o", (dir / "c.toml").string()});
  expect_refused(c, "props: is a directory, not a properties file");
  EXPECT_EQ(c.output.find("basic_filebuf"), std::string::npos) << c.output;
}

TEST(Hardening23, AMalformedStudyManifestIsOneLineNamingTheKey) {
  TempDir dir("delam-h23-manifest");
  const fs::path study = planned_study(dir);
  const json original = read_json(study / "manifest.json");
  json no_study = original;
  no_study.erase("study");
  json cases5 = original;
  cases5["cases"] = 5;
  json bad_step = original;
  bad_step["cases"][0]["steps"][0]["status"] = 7;
  for (const auto& [m, key] : std::vector<std::pair<json, std::string>>{
           {no_study, "study = (missing)"},
           {cases5, "cases = 5: expected a JSON array"},
           {bad_step, "cases[0].steps[0].status = 7: expected a string"}}) {
    write_json(study / "manifest.json", m);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"report", study.string(), "--no-plots"},
          std::vector<std::string>{"study", "status", study.string()}}) {
      const CommandOutput r = delam(args);
      expect_refused(r, "manifest.json: " + key);
      EXPECT_EQ(r.output.find("json.exception"), std::string::npos) << r.output;
    }
  }
}

}  // namespace
}  // namespace delam::test
