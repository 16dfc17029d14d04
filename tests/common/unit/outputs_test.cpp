// Issue 9, the shared mechanisms behind every command's outputs: -o normalisation and refusal
// (common/output_path.hpp), staging directories that never remove an earlier run's files, run.json
// that ends "failed" on any exception, and the wall-clock ETA of progress lines.
#include <gtest/gtest.h>

#include <filesystem>
#include <new>
#include <regex>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/output_path.hpp"
#include "delam/common/progress.hpp"
#include "delam/common/run_manifest.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

std::string refusal(const std::string& raw, OutputKind kind,
                    const std::vector<NamedInput>& inputs = {}) {
  try {
    normalize_output_path(raw, kind, inputs);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(OutputPath, TrailingSlashesAndDotsAreNormalisedAway) {
  TempDir dir("delam-unit-outpath");
  const fs::path base = dir.path();
  EXPECT_EQ(normalize_output_path((base / "out").string() + "/", OutputKind::new_directory),
            base / "out");
  EXPECT_EQ(normalize_output_path((base / "out").string() + "//", OutputKind::new_directory),
            base / "out");
  EXPECT_EQ(
      normalize_output_path((base / "a" / "." / "out").string() + "/", OutputKind::new_directory),
      base / "a" / "out");
}

TEST(OutputPath, EmptyDotRootAndDirectoryForAFileAreRefused) {
  EXPECT_NE(refusal("", OutputKind::new_directory).find("-o = \"\": empty output path"),
            std::string::npos);
  EXPECT_NE(refusal("", OutputKind::file).find("empty output path"), std::string::npos);
  EXPECT_NE(refusal(".", OutputKind::new_directory).find("names no new directory"),
            std::string::npos);
  EXPECT_NE(refusal("/", OutputKind::new_directory).find("names no new directory"),
            std::string::npos);
  EXPECT_NE(refusal("out.dump/", OutputKind::file).find("a file name is expected"),
            std::string::npos);
  TempDir dir("delam-unit-outpath");
  EXPECT_NE(refusal(dir.path().string(), OutputKind::file).find("is a directory"),
            std::string::npos);
}

TEST(OutputPath, SymbolicLinksAreResolvedOrRefusedWhenDangling) {
  TempDir dir("delam-unit-outpath");
  fs::create_symlink(dir / "nowhere", dir / "dangling");
  EXPECT_NE(refusal((dir / "dangling").string(), OutputKind::new_directory)
                .find("is a symbolic link to " + (dir / "nowhere").string() + ", which does not"),
            std::string::npos);
  EXPECT_NE(
      refusal((dir / "dangling").string() + "/", OutputKind::new_directory).find("symbolic link"),
      std::string::npos);
  fs::create_directories(dir / "real");
  fs::create_directory_symlink(dir / "real", dir / "link");
  EXPECT_EQ(normalize_output_path((dir / "link").string(), OutputKind::new_directory),
            fs::canonical(dir / "real"));
}

TEST(OutputPath, NonEmptyDirectoriesAndLeftoverStagingAreRefused) {
  TempDir dir("delam-unit-outpath");
  fs::create_directories(dir / "full");
  write_text(dir / "full" / "keep.txt", "precious");
  EXPECT_NE(refusal((dir / "full").string(), OutputKind::new_directory)
                .find("output exists and is not empty"),
            std::string::npos);
  write_text(dir / "plain", "a file");
  EXPECT_NE(refusal((dir / "plain").string(), OutputKind::new_directory)
                .find("exists and is not a directory"),
            std::string::npos);
  fs::create_directories(dir / "run.partial");
  EXPECT_NE(refusal((dir / "run").string(), OutputKind::new_directory)
                .find("run.partial: exists (an interrupted"),
            std::string::npos);
  EXPECT_EQ(normalize_output_path((dir / "run").string(), OutputKind::resumable_directory),
            dir / "run");
}

TEST(OutputPath, AnOutputThatIsOneOfTheInputsIsRefused) {
  TempDir dir("delam-unit-outpath");
  write_text(dir / "in.data", "data");
  fs::create_symlink(dir / "in.data", dir / "alias.data");
  for (const char* name : {"in.data", "alias.data"})
    EXPECT_NE(refusal((dir / name).string(), OutputKind::file, {{"--data", dir / "in.data"}})
                  .find("is the input --data"),
              std::string::npos)
        << name;
  // An input inside the staging directory of a resumed run.
  fs::create_directories(dir / "run.partial");
  write_text(dir / "run.partial" / "scenario.toml", "x");
  EXPECT_NE(refusal((dir / "run").string(), OutputKind::resumable_directory,
                    {{"SCENARIO", dir / "run.partial" / "scenario.toml"}})
                .find("contains the input SCENARIO"),
            std::string::npos);
  EXPECT_EQ(normalize_output_path((dir / "out.dump").string(), OutputKind::file,
                                  {{"--data", dir / "in.data"}}),
            dir / "out.dump");
}

TEST(StagedDirectory, NeverRemovesAResumedOrLeftoverStagingDirectory) {
  TempDir dir("delam-unit-staged");
  fs::create_directories(dir / "run.partial");
  write_text(dir / "run.partial" / "checkpoint.bin", "state");
  {
    StagedDirectory resumed(dir / "run", ExistingOutput::resume);
    EXPECT_TRUE(resumed.resumed());
  }  // destroyed without commit, as when a resume is refused
  EXPECT_EQ(read_text(dir / "run.partial" / "checkpoint.bin"), "state");
  EXPECT_THROW(StagedDirectory(dir / "run", ExistingOutput::refuse), Error);
  EXPECT_EQ(read_text(dir / "run.partial" / "checkpoint.bin"), "state");
  {
    StagedDirectory fresh(dir / "new/", ExistingOutput::refuse);
    EXPECT_EQ(fresh.path(), dir / "new.partial");
    EXPECT_TRUE(fs::is_directory(dir / "new.partial"));
  }
  EXPECT_FALSE(fs::exists(dir / "new.partial"));  // its own, uncommitted: removed
}

TEST(RunStatus, AnyExceptionLeavesRunJsonFailedWithTheReason) {
  TempDir dir("delam-unit-status");
  RunManifest m;
  m.model = "coarse";
  m.status = "running";
  write_run_manifest(dir.path(), m);
  EXPECT_THROW(run_with_failure_status(dir.path(), m, [] { throw std::bad_alloc(); }),
               std::bad_alloc);
  RunManifest back = read_run_manifest(dir.path());
  EXPECT_EQ(back.status, "failed");
  EXPECT_EQ(back.message, "out of memory (std::bad_alloc)");

  EXPECT_THROW(run_with_failure_status(dir.path(), m, [] { throw 42; }), int);
  EXPECT_EQ(read_run_manifest(dir.path()).message, "unknown exception");

  EXPECT_THROW(run_with_failure_status(dir.path(), m,
                                       [] { throw Error("final.vtk: could not be\nwritten"); }),
               Error);
  back = read_run_manifest(dir.path());
  EXPECT_EQ(back.status, "failed");
  EXPECT_EQ(back.message, "final.vtk: could not be written");

  run_with_failure_status(dir.path(), m, [] {});
  EXPECT_EQ(read_run_manifest(dir.path()).status, "failed");  // untouched when work succeeds
}

TEST(Progress, EtaIsAWallClockTimeOfDayAndTheTimeLeft) {
  const std::regex clock(R"(^ETA \d\d:\d\d:\d\d \(in 1 min 30 s\)$)");
  EXPECT_TRUE(std::regex_match(eta_text(90), clock)) << eta_text(90);
  EXPECT_NE(eta_text(2 * 3600 + 5 * 60).find("(in 2 h 05 min)"), std::string::npos);
  EXPECT_NE(eta_text(3 * 86400).find("-"), std::string::npos);  // a date when days away
  EXPECT_EQ(eta_text(std::nan("")), "");
  EXPECT_EQ(eta_text(-1), "");
  const Progress p("coarse fast", 200, 2.0, true, 0);
  EXPECT_EQ(p.toward_total(50).rfind("step 50/200 (25.0%)", 0), 0u) << p.toward_total(50);
  EXPECT_EQ(Progress("x", 0, 2.0, true).toward_total(5), "");
}

TEST(RunStatus, ProvenanceIsWrittenOnlyWhenGivenAndReadBack) {
  TempDir dir;
  RunManifest m;
  m.model = "coarse";
  write_run_manifest(dir.path(), m);
  EXPECT_EQ(read_text(dir / "run.json").find("provenance"), std::string::npos);
  m.provenance = {{"start", "from_run"}, {"from_run", "/runs/coarse"}};
  write_run_manifest(dir.path(), m);
  EXPECT_EQ(read_run_manifest(dir.path()).provenance, m.provenance);
  std::string text = read_text(dir / "run.json");
  text.replace(text.find("\"/runs/coarse\""), 14, "12");
  write_text(dir / "run.json", text);
  try {
    read_run_manifest(dir.path());
    FAIL() << "a non-string provenance value was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("provenance.from_run = 12: expected a string"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace delam::test
