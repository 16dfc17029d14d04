// common/atomic_output.hpp, the file half: a file is written under "<target>.tmp-<pid>" and only
// appears under its name, whole, on commit(); an uncommitted or failed write leaves nothing, and
// an existing file is replaced only by a complete new one. (StagedDirectory: outputs_test.cpp.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "support.hpp"

namespace delam {
namespace {
namespace fs = std::filesystem;

fs::path temporary_of(const fs::path& target) {
  return fs::path(target.string() + ".tmp-" + std::to_string(::getpid()));
}

TEST(AtomicFile, TheTargetAppearsOnlyOnCommitAndWhole) {
  test::TempDir dir("delam-unit-atomic");
  const fs::path target = dir / "out.txt";
  {
    AtomicFile f(target);
    f.write("first line\n");
    f.write(std::string(3 << 20, 'x'));  // beyond the 1 MiB stdio buffer
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(fs::exists(temporary_of(target)));
    f.commit();
    EXPECT_THROW(f.commit(), Error);  // "committed twice"
  }
  EXPECT_FALSE(fs::exists(temporary_of(target)));
  EXPECT_EQ(test::read_text(target), "first line\n" + std::string(3 << 20, 'x'));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, AnUncommittedFileLeavesNothingAndKeepsTheOldContent) {
  test::TempDir dir("delam-unit-atomic");
  const fs::path target = dir / "out.txt";
  test::write_text(target, "old\n");
  try {
    AtomicFile f(target);
    f.write("half of the new con");
    throw Error("the writer failed");
  } catch (const Error&) {
  }
  EXPECT_EQ(test::read_text(target), "old\n");
  EXPECT_FALSE(fs::exists(temporary_of(target)));
  write_file_atomically(target, "new\n");  // replaces it, complete
  EXPECT_EQ(test::read_text(target), "new\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator{}), 1);
}

TEST(AtomicFile, AnUnwritableTargetIsAnErrorNamingIt) {
  test::TempDir dir("delam-unit-atomic");
  const fs::path target = dir / "no-such-directory" / "out.txt";
  try {
    AtomicFile f(target);
    FAIL() << "opened";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), target.string() + ": cannot write: No such file or directory");
  }
  // A directory where the file should go: the rename fails and the temporary is removed.
  fs::create_directories(dir / "taken" / "inside");
  AtomicFile f(dir / "taken");
  f.write("x");
  EXPECT_THROW(f.commit(), Error);
  EXPECT_FALSE(fs::exists(temporary_of(dir / "taken")));
  EXPECT_TRUE(fs::is_directory(dir / "taken" / "inside"));
}

}  // namespace
}  // namespace delam
