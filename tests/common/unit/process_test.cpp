// common/process.hpp: children started from an argument vector (never a shell), their merged
// stdout/stderr line by line, exit codes and signals, working directory and process group.
#include "delam/common/process.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "delam/common/error.hpp"
#include "support.hpp"

namespace delam {
namespace {

struct Outcome {
  ProcessResult result;
  std::vector<std::string> lines;
};

Outcome run_child(const std::vector<std::string>& argv, const ProcessOptions& options = {}) {
  Outcome r;
  r.result = run_process(argv, options, [&](std::string_view l) { r.lines.emplace_back(l); });
  return r;
}

TEST(Process, ExitCodeAndStdoutThenStderrLineByLine) {
  const Outcome r =
      run_child({"/bin/sh", "-c", "echo one; echo two >&2; printf 'no newline'; exit 3"});
  EXPECT_EQ(r.result.exit_code, 3);
  EXPECT_EQ(r.result.term_signal, 0);
  EXPECT_FALSE(r.result.ok());
  EXPECT_EQ(r.result.describe(), "exit code 3");
  EXPECT_EQ(r.lines, (std::vector<std::string>{"one", "two", "no newline"}));
  EXPECT_TRUE(run_child({"/bin/true"}).result.ok());
}

TEST(Process, AKillingSignalIsReportedAsTheSignalNotAnExitCode) {
  const Outcome r = run_child({"/bin/sh", "-c", "kill -KILL $$"});
  EXPECT_EQ(r.result.exit_code, -1);
  EXPECT_EQ(r.result.term_signal, 9);
  EXPECT_FALSE(r.result.ok());
  EXPECT_EQ(r.result.describe(), "killed by signal 9 (Killed)");
}

TEST(Process, ArgumentsAreNeverInterpretedByAShell) {
  const Outcome r = run_child({"/bin/echo", "$HOME;", "*", "`id`", "a b"});
  EXPECT_EQ(r.lines, (std::vector<std::string>{"$HOME; * `id` a b"}));
}

TEST(Process, RunsInTheWorkingDirectoryAndInItsOwnProcessGroup) {
  test::TempDir dir("delam-unit-process");
  ProcessOptions options;
  options.working_dir = dir.path();
  options.new_process_group = true;
  int started = 0;
  options.on_start = [&](int pid) { started = pid; };
  // $$ is the shell's pid; field 5 of /proc/PID/stat is its process group.
  const Outcome r =
      run_child({"/bin/sh", "-c", "pwd -P; echo $$; cut -d' ' -f5 /proc/$$/stat"}, options);
  ASSERT_TRUE(r.result.ok()) << r.result.describe();
  ASSERT_EQ(r.lines.size(), 3u);
  EXPECT_EQ(r.lines[0], std::filesystem::canonical(dir.path()).string());
  EXPECT_EQ(r.lines[1], std::to_string(started));
  EXPECT_EQ(r.lines[2], std::to_string(started));  // the leader of its own group
  EXPECT_NE(started, ::getpgrp());
}

TEST(Process, AProgramThatCannotStartIsAnErrorNamingIt) {
  try {
    run_child({"/nonexistent/delam-no-such-program", "x"});
    FAIL() << "started";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot start /nonexistent/delam-no-such-program: No such file or directory");
  }
  EXPECT_THROW(run_child({}), Error);
}

TEST(Process, FindExecutableSearchesPathOrChecksAPath) {
  test::TempDir dir("delam-unit-find");
  const auto sh = find_executable("sh");
  ASSERT_TRUE(sh.has_value());
  EXPECT_EQ(sh->filename(), "sh");
  EXPECT_TRUE(std::filesystem::is_regular_file(*sh));
  EXPECT_EQ(find_executable("/bin/sh"), std::filesystem::path("/bin/sh"));
  EXPECT_FALSE(find_executable("delam-no-such-program-on-path").has_value());
  EXPECT_FALSE(find_executable("").has_value());
  // A file that exists but may not be executed is not an executable.
  test::write_text(dir / "script", "#!/bin/sh\n");
  EXPECT_FALSE(find_executable((dir / "script").string()).has_value());
  std::filesystem::permissions(dir / "script", std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add);
  EXPECT_EQ(find_executable((dir / "script").string()), dir / "script");
  EXPECT_FALSE(find_executable(dir.path().string()).has_value());  // a directory
}

// Issue 23: what --resume needs to identify a child beyond its pid and name. The start time is
// /proc/PID/stat field 22 (fixed at fork, the same across exec); the token is in the child's
// environment and nobody else's; the caller's own variable of that name is replaced.
TEST(Process, AChildIsIdentifiedByItsStartTimeAndEnvironmentToken) {
  ::setenv("DELAM_TEST_TOKEN", "inherited", 1);
  ProcessOptions o;
  o.extra_environment = {"DELAM_TEST_TOKEN=step-42"};
  std::optional<unsigned long long> ticks, again;
  bool has = false, has_other = false, has_inherited = false, parent_has = true;
  o.on_start = [&](int pid) {
    ticks = process_start_ticks(pid);
    has = process_has_environment(pid, "DELAM_TEST_TOKEN=step-42");
    has_other = process_has_environment(pid, "DELAM_TEST_TOKEN=step-43");
    has_inherited = process_has_environment(pid, "DELAM_TEST_TOKEN=inherited");
    parent_has = process_has_environment(static_cast<int>(::getpid()), "DELAM_TEST_TOKEN=step-42");
    again = process_start_ticks(pid);
  };
  const Outcome r = run_child({"/bin/sh", "-c", "echo \"$DELAM_TEST_TOKEN\"; sleep 0.2"}, o);
  ::unsetenv("DELAM_TEST_TOKEN");
  EXPECT_TRUE(r.result.ok());
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_EQ(r.lines[0], "step-42");
  ASSERT_TRUE(ticks.has_value());
  EXPECT_EQ(ticks, again);
  // Started after this process: a later tick count than ours.
  EXPECT_GE(*ticks, *process_start_ticks(static_cast<int>(::getpid())));
  EXPECT_TRUE(has);
  EXPECT_FALSE(has_other);
  EXPECT_FALSE(has_inherited);
  EXPECT_FALSE(parent_has);
  EXPECT_FALSE(process_start_ticks(0).has_value());
  EXPECT_FALSE(process_has_environment(-1, "X=1"));
}

}  // namespace
}  // namespace delam
