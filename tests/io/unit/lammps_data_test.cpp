// LAMMPS data files: exact round trip, strict errors with file and line.
#include "delam/io/lammps_data.hpp"

#include <gtest/gtest.h>

#include "delam/coarse/lammps_files.hpp"
#include "delam/common/error.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::io {
namespace {

const char* kSmall = R"(title line

4 atoms
1 atom types
2 bonds
1 bond types
1 impropers
1 improper types

0 10 xlo xhi
0 10 ylo yhi
-1 5 zlo zhi

Masses

1 1.0

Atoms # molecular

1 1 1 1.0 1.0 1.0
2 1 1 2.0 1.0 1.0
3 1 1 1.5 2.0 1.0
4 1 1 2.5 2.0 1.0

Bonds

1 1 1 2
2 1 2 3

Impropers

1 1 1 2 3 4
)";

std::string error_of(const std::string& text) {
  test::TempDir dir;
  test::write_text(dir / "bad.data", text);
  try {
    read_lammps_data(dir / "bad.data");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string edit(std::string text, const std::string& from, const std::string& to) {
  auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(LammpsData, ReadsTheSmallFile) {
  test::TempDir dir;
  test::write_text(dir / "ok.data", kSmall);
  const LammpsData d = read_lammps_data(dir / "ok.data");
  EXPECT_EQ(d.style, AtomStyle::molecular);
  ASSERT_EQ(d.atoms.size(), 4u);
  EXPECT_EQ(d.bonds.size(), 2u);
  ASSERT_EQ(d.impropers.size(), 1u);
  EXPECT_EQ(d.impropers[0].atoms[3], 4);
  EXPECT_DOUBLE_EQ(d.atoms[2].x.x, 1.5);
  EXPECT_DOUBLE_EQ(d.box.lo.z, -1);
}

TEST(LammpsData, RoundTripIsExactIncludingImagesAndVelocities) {
  auto s = scenario::parse_scenario(R"(schema = 1
name = "rt"
[sheet]
size_nm = [3.0, 3.0]
boundary = "periodic"
)",
                                    "rt.toml");
  coarse::System sys = coarse::build_flat_sheet(s);
  test::perturb_into_contact(sys, 1, 7.0, 0.3, 1.0);  // moves some particles across the seams
  test::TempDir dir;
  test::write_text(dir / "rt.data", format_lammps_data(coarse::to_lammps_data(sys, "rt")));
  const coarse::System back =
      coarse::system_from_data(s, read_lammps_data(dir / "rt.data"), "rt.data");
  ASSERT_EQ(back.state.x.size(), sys.state.x.size());
  for (std::size_t i = 0; i < sys.state.x.size(); ++i) {
    EXPECT_NEAR(back.state.x[i].x, sys.state.x[i].x, 1e-12);  // unwrapped via image flags
    EXPECT_EQ(back.state.x[i].z, sys.state.x[i].z);
    EXPECT_EQ(back.state.v[i], sys.state.v[i]);
  }
  EXPECT_EQ(back.topology.quads.size(), sys.topology.quads.size());
}

TEST(LammpsData, InfersTheAtomStyleFromColumnCounts) {
  test::TempDir dir;
  test::write_text(dir / "a.data",
                   "t\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo "
                   "zhi\n\nAtoms\n\n1 1 0.1 0.2 0.3 0 0 0\n2 1 0.4 0.5 0.6 1 0 0\n");
  const LammpsData d = read_lammps_data(dir / "a.data");
  EXPECT_EQ(d.style, AtomStyle::atomic);
  EXPECT_EQ(d.atoms[1].image[0], 1);
  test::write_text(dir / "f.data",
                   "t\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # "
                   "full\n\n1 7 1 -0.5 0.1 0.2 0.3\n");
  const LammpsData f = read_lammps_data(dir / "f.data");
  EXPECT_EQ(f.style, AtomStyle::full);
  EXPECT_EQ(f.atoms[0].molecule, 7);
  EXPECT_DOUBLE_EQ(f.atoms[0].charge, -0.5);
}

TEST(LammpsData, ErrorsNameTheFileAndLine) {
  EXPECT_NE(error_of(edit(kSmall, "3 1 1 1.5", "2 1 1 1.5"))
                .find("bad.data:22: Atoms: duplicate atom id 2"),
            std::string::npos);
  EXPECT_NE(error_of(edit(kSmall, "2 1 2 3", "2 1 2 9"))
                .find("bond 2 names atom 9, which is not in the Atoms section"),
            std::string::npos);
  EXPECT_NE(error_of(edit(kSmall, "1 1 1 2 3 4", "1 1 1 2 3 5")).find("improper 1 names atom 5"),
            std::string::npos);
  EXPECT_NE(error_of(edit(kSmall, "4 atoms", "5 atoms")).find("Bonds"), std::string::npos);
  EXPECT_NE(error_of(std::string(kSmall).substr(0, std::string(kSmall).find("4 1 1 2.5")))
                .find("file ends inside the Atoms section (3 of 4 lines read)"),
            std::string::npos);
  EXPECT_NE(error_of(edit(kSmall, "2 1 1 2.0 1.0 1.0", "2 1 1 2.0 abc 1.0"))
                .find("bad.data:21: expected a finite number y"),
            std::string::npos);
  EXPECT_NE(error_of(edit(kSmall, "Impropers\n", "Improperz\n"))
                .find("unknown or misplaced line \"Improperz\""),
            std::string::npos);
  EXPECT_NE(
      error_of(edit(kSmall, "1 1 1 2 3 4", "1 2 1 2 3 4")).find("improper type 2 out of range"),
      std::string::npos);
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  EXPECT_NE(error_of("hello\nworld\n").find("no \"N atoms\" line"), std::string::npos);
}

// Issue 9 section 5: a zero-size (or inverted) box used to be accepted (and evaluated).
TEST(LammpsData, ZeroOrInvertedBoxIsRefusedAtItsLine) {
  EXPECT_NE(error_of(edit(kSmall, "0 10 ylo yhi", "3 3 ylo yhi"))
                .find("bad.data:11: ylo yhi = 3 3: the box has zero extent along y"),
            std::string::npos)
      << error_of(edit(kSmall, "0 10 ylo yhi", "3 3 ylo yhi"));
  EXPECT_NE(error_of(edit(kSmall, "-1 5 zlo zhi", "5 -1 zlo zhi"))
                .find("bad.data:12: zlo zhi = 5 -1: the box has negative extent along z"),
            std::string::npos);
}

// Issue 9 section 3: a header declaring more rows than the file can hold is refused before the
// arrays are allocated (4e8 atoms in a small file used to end in std::bad_alloc).
TEST(LammpsData, DeclaredCountsAreCheckedAgainstTheFileSize) {
  const std::string msg = error_of(edit(kSmall, "4 atoms", "400000000 atoms"));
  EXPECT_NE(msg.find("bad.data:3: header declares 400000000 atoms, but the"), std::string::npos)
      << msg;
  EXPECT_NE(error_of(edit(kSmall, "2 bonds", "1000000000000 bonds")).find("header declares"),
            std::string::npos);
  EXPECT_NE(error_of(edit(kSmall, "1 atom types", "2000000000 atom types"))
                .find("type count 2000000000 is outside 0..1000000"),
            std::string::npos);
}

}  // namespace
}  // namespace delam::io
