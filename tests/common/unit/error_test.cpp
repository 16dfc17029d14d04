// common/error.hpp: every message delam shows a user is one line of the documented shape
// "FILE[:LINE]: KEY = VALUE: why", and failure_reason() names what ended a run.
#include "delam/common/error.hpp"

#include <gtest/gtest.h>

#include <new>
#include <stdexcept>
#include <string>

namespace delam {
namespace {

TEST(Error, OneLineCollapsesNewlinesTabsAndRunsOfSpaces) {
  EXPECT_EQ(one_line("a\nb\r\nc\td"), "a b c d");
  EXPECT_EQ(one_line("two  spaces and a trailing newline\n"), "two spaces and a trailing newline");
  EXPECT_EQ(one_line(""), "");
  EXPECT_EQ(one_line("\n\t \n"), "");
  // The message an Error carries is already one line, whatever it was given.
  EXPECT_STREQ(Error("final.vtk: could not be\nwritten").what(), "final.vtk: could not be written");
}

TEST(Error, InputErrorNamesFileLineKeyValueAndReason) {
  EXPECT_STREQ(InputError("a.toml", 12, "sheet.layers", "0", "must be at least 1").what(),
               "a.toml:12: sheet.layers = 0: must be at least 1");
  // Line 0 means unknown: the ":0" is left out rather than pointing at a line that is not there.
  EXPECT_STREQ(InputError("a.toml", 0, "sheet.layers", "0", "must be at least 1").what(),
               "a.toml: sheet.layers = 0: must be at least 1");
  EXPECT_STREQ(InputError("b.data", 3, "header declares 2 atoms").what(),
               "b.data:3: header declares 2 atoms");
  EXPECT_STREQ(InputError("b.data", 0, "empty file").what(), "b.data: empty file");
  // An InputError is an Error, so the CLI's single catch prints it.
  try {
    throw InputError("c.toml", 1, "k", "v", "why");
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "c.toml:1: k = v: why");
  }
}

TEST(Error, FailureReasonSaysOutOfMemoryAndOtherwiseTheMessage) {
  auto reason = [](auto thrown) {
    try {
      throw thrown;
    } catch (...) {
      return failure_reason(std::current_exception());
    }
  };
  EXPECT_EQ(reason(std::bad_alloc()), "out of memory (std::bad_alloc)");
  EXPECT_EQ(reason(std::bad_array_new_length()).rfind("out of memory: an array too large", 0), 0u);
  EXPECT_EQ(reason(std::runtime_error("disk\nfull")), "disk full");
  EXPECT_EQ(reason(Error("x.h5: cannot write")), "x.h5: cannot write");
  EXPECT_EQ(reason(42), "unknown exception");
  EXPECT_EQ(failure_reason(nullptr), "unknown failure");
}

}  // namespace
}  // namespace delam
