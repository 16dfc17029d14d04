// The coarse model read from a LAMMPS data file (coarse/lammps_files.hpp): a file whose atom
// style cannot carry the sheet's bonds is refused with its name. (The data file format itself is
// io's, tests/io/unit/lammps_data_test.cpp.)
#include "delam/coarse/lammps_files.hpp"

#include <gtest/gtest.h>

#include "delam/common/error.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::io {
namespace {

TEST(LammpsData, CoarseModelRejectsFilesThatCannotCarryIt) {
  test::TempDir dir;
  test::write_text(dir / "a.data",
                   "t\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # "
                   "atomic\n\n1 1 0.1 0.2 0.3\n");
  auto s = scenario::parse_scenario(scenario::builtin_two_particles_toml(), "builtin");
  try {
    coarse::system_from_data(s, read_lammps_data(dir / "a.data"), "a.data");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a.data: atom style atomic has no bonds"),
              std::string::npos);
  }
}
}  // namespace
}  // namespace delam::io
