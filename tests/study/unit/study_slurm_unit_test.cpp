// `delam study emit-slurm`: every value that goes into a batch script is checked against
// Slurm's syntax (sbatch --time, --mem, names) and refused with "KEY = VALUE: why"; the scheduler
// states `delam study status` shows come from the submissions file and the task outputs.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "delam/study/slurm.hpp"
#include "delam/study/study.hpp"
#include "support.hpp"

namespace {
namespace fs = std::filesystem;
using delam::study::check_slurm_options;
using delam::study::slurm_time_seconds;
using delam::study::SlurmOptionError;
using delam::study::SlurmOptions;

delam::study::Study two_cases() {
  delam::study::Study st;
  st.name = "s";
  delam::study::Case a, b;
  a.name = "a";
  a.models = {"coarse"};
  b.name = "b";
  b.models = {"coarse", "A"};
  st.cases = {a, b};
  return st;
}

/// The message of check_slurm_options with `edit` applied to the default options, or "".
template <class F>
std::string refusal(F edit) {
  SlurmOptions o;
  o.delam = "/usr/bin/delam";
  edit(o);
  try {
    check_slurm_options(two_cases(), o);
  } catch (const SlurmOptionError& e) {
    return e.what();
  }
  return "";
}

TEST(SlurmOptions, TimeLimitsInEachOfSbatchsSixFormsAreSeconds) {
  EXPECT_EQ(slurm_time_seconds("--time", "90"), 5400);
  EXPECT_EQ(slurm_time_seconds("--time", "10:30"), 630);
  EXPECT_EQ(slurm_time_seconds("--time", "24:00:00"), 86400);
  EXPECT_EQ(slurm_time_seconds("--time", "2-12"), 2 * 86400 + 12 * 3600);
  EXPECT_EQ(slurm_time_seconds("--time", "1-02:03"), 86400 + 2 * 3600 + 180);
  EXPECT_EQ(slurm_time_seconds("--time", "1-02:03:04"), 86400 + 2 * 3600 + 184);
}

TEST(SlurmOptions, BadTimeLimitsAreRefusedWithKeyValueAndWhy) {
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.time = "banana";
            }).rfind("--time = banana: not a Slurm time limit", 0),
            0u);
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.time = "";
            }).rfind("--time = \"\": not a Slurm time limit", 0),
            0u);
  for (const char* bad : {"1:2:3:4", "10:75", "1-25", "-1", "1--2", "1:", ":5", " 10", "10 ", "1e3",
                          "0x10", "99999999999"})
    EXPECT_NE(refusal([&](SlurmOptions& o) { o.time = bad; }).find("not a Slurm time limit"),
              std::string::npos)
        << bad;
  EXPECT_NE(refusal([](SlurmOptions& o) { o.time = "0"; }).find("a zero time limit"),
            std::string::npos);
  EXPECT_NE(refusal([](SlurmOptions& o) { o.time = "0:30"; }).find("under a minute"),
            std::string::npos);
  EXPECT_EQ(
      refusal([](SlurmOptions& o) { o.collect_time = "soon"; }).rfind("--collect-time = soon:", 0),
      0u);
}

TEST(SlurmOptions, TimePerModelMustNameAModelOfTheStudy) {
  EXPECT_EQ(refusal([](SlurmOptions& o) { o.model_time["A"] = "2-00:00:00"; }), "");
  EXPECT_EQ(refusal([](SlurmOptions& o) { o.model_time["B"] = "10"; }),
            "--time-for = B=10: study s runs no model B");
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.model_time["A"] = "x";
            }).rfind("--time-for A = x: not a Slurm time limit", 0),
            0u);
}

TEST(SlurmOptions, NamesThatWouldNeedQuotingInSbatchLinesAreRefused) {
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.partition = "short,long";
              o.account = "grp-1";
              o.qos = "normal";
            }),
            "");
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.partition = "short\n#SBATCH --x";
            }).rfind("--partition = short\\n#SBATCH --x: use only letters", 0),
            0u);
  EXPECT_NE(refusal([](SlurmOptions& o) { o.partition = "a b"; }).find("use only letters"),
            std::string::npos);
  EXPECT_NE(refusal([](SlurmOptions& o) { o.partition = "a,,b"; }).find("empty list item"),
            std::string::npos);
  EXPECT_NE(refusal([](SlurmOptions& o) { o.account = "a,b"; }).find("use only letters"),
            std::string::npos);
  EXPECT_NE(refusal([](SlurmOptions& o) { o.qos = "$(reboot)"; }).find("--qos = $(reboot):"),
            std::string::npos);
}

TEST(SlurmOptions, MemoryIsANumberWithAnOptionalUnit) {
  for (const char* ok : {"4000", "4G", "512m", "1T", "64K"})
    EXPECT_EQ(refusal([&](SlurmOptions& o) { o.mem = ok; }), "") << ok;
  for (const char* bad : {"4GB", "G", "-1G", "4.5G", "4 G", "lots"})
    EXPECT_NE(refusal([&](SlurmOptions& o) { o.mem = bad; }).find("not a Slurm memory size"),
              std::string::npos)
        << bad;
  EXPECT_NE(refusal([](SlurmOptions& o) { o.mem = "0"; }).find("all of a node's memory"),
            std::string::npos);
}

TEST(SlurmOptions, ThreadAndRankCountsWithinOneTasksReach) {
  EXPECT_EQ(refusal([](SlurmOptions& o) { o.threads = 100000; }),
            "--threads = 100000: must be 1 to 1024 (one Slurm task's CPUs)");
  EXPECT_EQ(refusal([](SlurmOptions& o) { o.threads = 0; }),
            "--threads = 0: must be 1 to 1024 (one Slurm task's CPUs)");
  EXPECT_NE(refusal([](SlurmOptions& o) { o.np = -2; }).find("--np = -2: must be 1 to 65536"),
            std::string::npos);
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.np = 128;
              o.threads = 64;
            }),
            "");
}

TEST(SlurmOptions, ModulesAreModuleNamesNotCommands) {
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.modules = {"lammps/2023.08-foss-2023a", "GCC/12.3.0", "gcc+mpi"};
            }),
            "");
  EXPECT_EQ(refusal([](SlurmOptions& o) {
              o.modules = {"x; cmd"};
            }).rfind("--module = x; cmd: a module name has only letters", 0),
            0u);
  EXPECT_NE(refusal([](SlurmOptions& o) { o.modules = {"--force"}; }).find("not an option"),
            std::string::npos);
  EXPECT_NE(refusal([](SlurmOptions& o) { o.modules = {""}; }).find("empty module name"),
            std::string::npos);
}

TEST(SlurmOptions, PathsWithControlCharactersAndMissingEnvFilesAreRefused) {
  EXPECT_NE(refusal([](SlurmOptions& o) {
              o.lmp = "lmp\nrm -rf ~";
            }).find("--lmp = lmp\\nrm -rf ~: a path with a newline"),
            std::string::npos);
  EXPECT_NE(
      refusal([](SlurmOptions& o) { o.delam = "/opt/de\tlam"; }).find("--delam = /opt/de\\tlam"),
      std::string::npos);
  EXPECT_NE(refusal([](SlurmOptions& o) {
              o.env_file = "/nonexistent/env.sh";
            }).find("--env-file = /nonexistent/env.sh: not a readable file"),
            std::string::npos);
  // A path with spaces and quotes is fine: it is quoted for bash, never put in an #SBATCH line.
  delam::test::TempDir tmp("delam-slurm-env");
  const fs::path env = tmp.path() / "my env's file.sh";
  std::ofstream(env) << "export X=1\n";
  EXPECT_EQ(refusal([&](SlurmOptions& o) {
              o.env_file = env;
              o.lmp = "/opt/my lammps/lmp";
            }),
            "");
}

TEST(SlurmStatus, SchedulerStatesFromTheSubmissionsAndTheTaskOutputs) {
  delam::test::TempDir tmp("delam-slurm-status");
  const fs::path d = tmp.path();
  fs::create_directories(d / "slurm");
  // Two submissions: cases 0-3 as job 41, then 1 and 3 again as job 57; garbage is skipped.
  std::ofstream(d / "slurm/jobs.tsv") << "41\t0-3\nnot a line\n57\t1,3\n../x\t2\n";
  std::ofstream(d / "slurm/case-57_1.out")
      << "study ...\nslurmstepd: error: *** JOB 58 ON vm CANCELLED AT 2026-12-25T01:02:03 DUE TO "
         "TIME LIMIT ***\n";
  std::ofstream(d / "slurm/case-57_3.out")
      << "slurmstepd: error: *** JOB 60 ON vm CANCELLED AT 2026-12-25T01:02:03 ***\n";
  // PATH without squeue: the states come from the task outputs alone.
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path ? old_path : "";
  ::setenv("PATH", "/nonexistent", 1);
  const auto s = delam::study::scheduler_states(d, 5);
  ::setenv("PATH", saved.c_str(), 1);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0], "ENDED (job 41_0)");
  EXPECT_EQ(s[1], "TIMEOUT (job 57_1)");
  EXPECT_EQ(s[2], "ENDED (job 41_2)");
  EXPECT_EQ(s[3], "CANCELLED (job 57_3)");
  EXPECT_EQ(s[4], "");
}

}  // namespace
