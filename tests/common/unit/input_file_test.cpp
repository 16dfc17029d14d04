// Issue 9 sections 3 and 6: every file read whole goes through delam::read_input_file, which
// refuses directories, FIFOs and devices at once and caps the size; readers built on it say so.
#include "delam/common/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "delam/common/error.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam {
namespace {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(InputFile, ReadsARegularFileWhole) {
  test::TempDir dir;
  test::write_text(dir / "a.txt", "hello\nworld\n");
  EXPECT_EQ(read_input_file(dir / "a.txt", "text file", 100), "hello\nworld\n");
  test::write_text(dir / "empty.txt", "");
  EXPECT_EQ(read_input_file(dir / "empty.txt", "text file", 100), "");
}

TEST(InputFile, RefusesDirectoriesFifosDevicesAndOversizeFiles) {
  test::TempDir dir;
  EXPECT_EQ(error_of([&] { read_input_file(dir.path(), "scenario file", 100); }),
            dir.path().string() + ": is a directory, not a scenario file");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  // No writer: a blocking open would hang here.
  EXPECT_EQ(error_of([&] { read_input_file(dir / "fifo", "scenario file", 100); }),
            (dir / "fifo").string() + ": is a FIFO, not a regular file (expected a scenario file)");
  EXPECT_EQ(error_of([&] { read_input_file("/dev/zero", "LAMMPS data file", 100); }),
            "/dev/zero: is a device, not a regular file (expected a LAMMPS data file)");
  test::write_text(dir / "big.txt", std::string(101, 'x'));
  EXPECT_EQ(
      error_of([&] { read_input_file(dir / "big.txt", "run.json", 100); }),
      (dir / "big.txt").string() + ": is 101 bytes, more than the 100 bytes limit for a run.json");
  EXPECT_NE(error_of([&] {
              read_input_file(dir / "missing", "run.json", 100);
            }).find("missing: cannot open run.json: No such file or directory"),
            std::string::npos);
}

// A directory given as a scenario used to say "schema: required key is missing", /dev/zero was
// read for 2 GB first.
TEST(InputFile, ScenarioReaderSaysWhatThePathIs) {
  test::TempDir dir;
  EXPECT_EQ(error_of([&] { scenario::read_scenario(dir.path()); }),
            dir.path().string() + ": is a directory, not a scenario file");
  EXPECT_EQ(error_of([&] { scenario::read_scenario("/dev/zero"); }),
            "/dev/zero: is a device, not a regular file (expected a scenario file)");
  EXPECT_EQ(error_of([&] { io::read_lammps_data("/dev/zero"); }),
            "/dev/zero: is a device, not a regular file (expected a LAMMPS data file)");
}

// A malformed run.json gave the JSON library's exception text (and a JSON value of the wrong type
// escaped as nlohmann::json::type_error with no file name at all).
TEST(InputFile, MalformedRunJsonIsOneLineNamingTheFile) {
  test::TempDir dir;
  const std::string file = (dir / "run.json").string();
  test::write_text(dir / "run.json",
                   "{\n  \"format\": \"delam-run\",\n  \"version\": 1,\n  oops\n}\n");
  std::string msg = error_of([&] { read_run_manifest(dir.path()); });
  EXPECT_EQ(msg.rfind(file + ":4: malformed JSON", 0), 0u) << msg;
  EXPECT_EQ(msg.find("json.exception"), std::string::npos) << msg;
  test::write_text(dir / "run.json", "[1, 2]\n");
  EXPECT_EQ(error_of([&] { read_run_manifest(dir.path()); }),
            file + ": expected a JSON object, found a JSON array");
  test::write_text(dir / "run.json",
                   R"({"format": "delam-run", "version": 1, "status": 7, "outputs": {}})");
  EXPECT_EQ(error_of([&] { read_run_manifest(dir.path()); }),
            file + ": status = 7: expected a string");
  test::write_text(dir / "run.json",
                   R"({"format": "delam-run", "version": 1, "outputs": {"final_dump": 3}})");
  EXPECT_EQ(error_of([&] { read_run_manifest(dir.path()); }),
            file + ": outputs.final_dump = 3: expected a string (a file name)");
  test::write_text(dir / "run.json", R"({"format": "delam-run", "version": "1"})");
  EXPECT_EQ(error_of([&] { read_run_manifest(dir.path()); }),
            file + ": version = \"1\": unsupported run.json version (this delam reads 1)");
}

}  // namespace
}  // namespace delam
