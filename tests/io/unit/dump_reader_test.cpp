// The fast LAMMPS dump reader on hand-made files: layouts, coordinate styles, frames, exact number
// conversion, and every bad-input path (one-line errors naming file and line).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <random>

#include "delam/common/error.hpp"
#include "delam/io/lammps_dump.hpp"
#include "support.hpp"

namespace delam::test {
namespace {

const char* kHeader =
    "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp mm\n"
    "-10 10\n-5 15\n-2 30\nITEM: ATOMS {}\n";

std::string frame(int step, const std::string& columns, const std::vector<std::string>& rows) {
  std::string s = fmt::format(fmt::runtime(kHeader), step, rows.size(), columns);
  for (const auto& r : rows) s += r + "\n";
  return s;
}

/// Expect read_dump_frame (or dump_positions) to throw an InputError mentioning all `parts`.
template <class F>
void expect_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no error thrown";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(DumpReader, AnyColumnOrderUnsortedAtomsLastFrameByDefault) {
  TempDir dir("delam-dump");
  const auto file = dir / "a.dump";
  write_text(file, frame(0, "z type id y x", {"3 1 2 2 1", "6 1 1 5 4"}) +
                       frame(100, "z type id y x", {"30 1 2 20 10", "60 2 1 50 40"}));
  const io::DumpFrame f = io::read_dump_frame(file.string());
  EXPECT_EQ(f.timestep, 100);
  EXPECT_EQ(f.first_atom_line, 11 + 9 + 1);
  const io::DumpPositions p = io::dump_positions(f);
  EXPECT_EQ(p.style, io::CoordinateStyle::wrapped);
  ASSERT_EQ(p.ids, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(p.x[0], (Vec3{40, 50, 60}));
  EXPECT_EQ(p.x[1], (Vec3{10, 20, 30}));
  EXPECT_EQ(p.rows, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(io::dump_column_sorted(f, p, "type"), (std::vector<double>{2, 1}));

  io::DumpReadOptions first;
  first.frame = 0;
  const io::DumpFrame f0 = io::read_dump_frame(file.string(), first);
  EXPECT_EQ(f0.timestep, 0);
  EXPECT_EQ(io::dump_positions(f0).x[0], (Vec3{4, 5, 6}));
  first.frame = -2;
  EXPECT_EQ(io::read_dump_frame(file.string(), first).timestep, 0);

  const auto index = io::scan_dump(file.string());
  ASSERT_EQ(index.size(), 2u);
  EXPECT_EQ(index[1].timestep, 100);
  EXPECT_EQ(index[1].line, 12);
  EXPECT_EQ(index[1].atoms, 2);
  EXPECT_EQ(io::read_dump(file.string()).size(), 2u);
}

TEST(DumpReader, SelectedColumnsOnly) {
  TempDir dir("delam-dump");
  const auto file = dir / "a.dump";
  write_text(file, frame(5, "id x y z c_stress[1] c_stress[2]", {"1 0 0 0 7 8", "2 1 1 1 9 10"}));
  io::DumpReadOptions opt;
  opt.columns = {"c_stress[2]", "x", "y", "z"};
  const io::DumpFrame f = io::read_dump_frame(file.string(), opt);
  EXPECT_EQ(f.columns, (std::vector<std::string>{"c_stress[2]", "x", "y", "z"}));
  EXPECT_EQ(f.values, (std::vector<double>{8, 0, 0, 0, 10, 1, 1, 1}));
  opt.columns = {"vx"};
  expect_error([&] { io::read_dump_frame(file.string(), opt); }, {"a.dump:9", "no column \"vx\""});
}

TEST(DumpReader, CoordinateStylesImagesAndTriclinicBox) {
  // A triclinic box written by our writer the way LAMMPS writes it (bounding box + tilts).
  io::DumpFrame w;
  w.timestep = 7;
  w.box.lo = {-1, -2, -3};
  w.box.hi = {9, 18, 27};
  w.box.xy = 2.5;
  w.box.xz = -1.5;
  w.box.yz = 0.75;
  w.box.triclinic = true;
  w.columns = {"xs", "ys", "zs", "ix", "iy", "iz", "xsu", "ysu", "zsu"};
  w.ids = {3, 1};
  const double s[2][3] = {{0.25, 0.5, 0.125}, {0.9, 0.1, 0.6}};
  const int im[2][3] = {{1, -2, 0}, {0, 1, -1}};
  for (int a = 0; a < 2; ++a) {
    for (int d = 0; d < 3; ++d) w.values.push_back(s[a][d]);
    for (int d = 0; d < 3; ++d) w.values.push_back(im[a][d]);
    for (int d = 0; d < 3; ++d) w.values.push_back(s[a][d] + im[a][d]);
  }
  std::string text;
  io::append_dump_frame(text, w);
  EXPECT_NE(text.find("ITEM: BOX BOUNDS xy xz yz pp pp pp"), std::string::npos);
  TempDir dir("delam-dump");
  write_text(dir / "t.dump", text);
  const io::DumpFrame f = io::read_dump_frame((dir / "t.dump").string());
  EXPECT_TRUE(f.box.triclinic);
  EXPECT_NEAR(f.box.lo.x, -1, 1e-12);
  EXPECT_NEAR(f.box.hi.x, 9, 1e-12);
  EXPECT_NEAR(f.box.lo.y, -2, 1e-12);
  EXPECT_NEAR(f.box.hi.y, 18, 1e-12);
  EXPECT_DOUBLE_EQ(f.box.xy, 2.5);
  const Vec3 A{10, 0, 0}, B{2.5, 20, 0}, C{-1.5, 0.75, 30}, lo{-1, -2, -3};
  auto expected = [&](int a, bool images) {
    Vec3 p = lo + s[a][0] * A + s[a][1] * B + s[a][2] * C;
    if (images) p += im[a][0] * A + im[a][1] * B + im[a][2] * C;
    return p;
  };
  const io::DumpPositions p = io::dump_positions(f);
  EXPECT_EQ(p.style, io::CoordinateStyle::scaled_unwrapped);  // xsu preferred over xs + images
  ASSERT_EQ(p.ids, (std::vector<std::int64_t>{1, 3}));
  for (int a = 0; a < 2; ++a) {
    const Vec3 e = expected(1 - a, true);
    EXPECT_NEAR(p.x[a].x, e.x, 1e-12);
    EXPECT_NEAR(p.x[a].y, e.y, 1e-12);
    EXPECT_NEAR(p.x[a].z, e.z, 1e-12);
  }
  // Without xsu: scaled + images gives the same unwrapped positions.
  io::DumpReadOptions opt;
  opt.columns = {"xs", "ys", "zs", "ix", "iy", "iz"};
  const io::DumpPositions q =
      io::dump_positions(io::read_dump_frame((dir / "t.dump").string(), opt));
  EXPECT_EQ(q.style, io::CoordinateStyle::scaled_images);
  EXPECT_NEAR(norm(q.x[0] - p.x[0]), 0, 1e-12);
  opt.columns = {"xs", "ys", "zs"};
  const io::DumpPositions r =
      io::dump_positions(io::read_dump_frame((dir / "t.dump").string(), opt));
  EXPECT_EQ(r.style, io::CoordinateStyle::scaled);
  EXPECT_NEAR(norm(r.x[0] - expected(1, false)), 0, 1e-12);
}

TEST(DumpReader, UnitsAndTimeItemsAndCrLf) {
  TempDir dir("delam-dump");
  std::string text = "ITEM: UNITS\nmetal\nITEM: TIME\n0.5\n" + frame(10, "id x y z", {"1 1 2 3"}) +
                     "ITEM: TIME\n1.0\n" + frame(20, "id x y z", {"1 4 5 6"});
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  write_text(dir / "u.dump", crlf + "\n\n");
  const io::DumpFrame f = io::read_dump_frame((dir / "u.dump").string());
  EXPECT_EQ(f.timestep, 20);
  EXPECT_EQ(io::dump_positions(f).x[0], (Vec3{4, 5, 6}));
}

TEST(DumpReader, NumbersConvertExactlyLikeFromChars) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mag(-30, 30);
  std::string rows;
  std::vector<double> expect;
  const char* formats[] = {"{:g}", "{:.17g}", "{:e}", "{:.3f}", "{:.10g}", "{:.16e}"};
  int id = 1;
  for (int k = 0; k < 3000; ++k) {
    const double v = std::pow(10.0, mag(rng)) * (k % 2 ? -1 : 1);
    const std::string t = fmt::format(fmt::runtime(formats[k % 6]), v);
    double ref;
    std::from_chars(t.data(), t.data() + t.size(), ref);
    expect.push_back(ref);
    rows += fmt::format("{} {} 0 0\n", id++, t);
  }
  for (const char* t :
       {"+1.5", "0", "-0.0", "1E5", "12345678901234567890", "0.000000000000000000001234",
        "4.9406564584124654e-324", "1.7976931348623157e308", "123.", ".5"}) {
    double ref;
    const char* s = *t == '+' ? t + 1 : t;
    std::from_chars(s, s + std::strlen(s), ref);
    expect.push_back(ref);
    rows += fmt::format("{} {} 0 0\n", id++, t);
  }
  TempDir dir("delam-dump");
  write_text(dir / "n.dump", fmt::format(fmt::runtime(kHeader), 0, id - 1, "id x y z") + rows);
  const io::DumpFrame f = io::read_dump_frame((dir / "n.dump").string());
  ASSERT_EQ(f.ids.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    const double got = f.values[i * 3];
    ASSERT_EQ(std::memcmp(&got, &expect[i], sizeof(double)), 0)
        << "row " << i << ": " << got << " vs " << expect[i];
  }
}

TEST(DumpReader, ThreadedParseMatchesSerial) {
  std::string rows;
  const int n = 50000;
  for (int i = 0; i < n; ++i)
    rows += fmt::format("{} {} {} {}\n", n - i, i * 0.5, -i * 0.25, std::sin(i));
  TempDir dir("delam-dump");
  write_text(dir / "t.dump", fmt::format(fmt::runtime(kHeader), 0, n, "id x y z") + rows);
  io::DumpReadOptions o1, o2;
  o2.threads = 3;
  const io::DumpFrame a = io::read_dump_frame((dir / "t.dump").string(), o1);
  const io::DumpFrame b = io::read_dump_frame((dir / "t.dump").string(), o2);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.values, b.values);
  // An error in the last chunk reports the right line.
  rows += "50001 1 2\n";
  write_text(dir / "e.dump", fmt::format(fmt::runtime(kHeader), 0, n + 1, "id x y z") + rows);
  expect_error([&] { io::read_dump_frame((dir / "e.dump").string(), o2); },
               {fmt::format("e.dump:{}", 9 + n + 1), "expected 4 columns, found 3"});
}

TEST(DumpReader, BadInputNamesFileAndLine) {
  TempDir dir("delam-dump");
  auto check = [&](const std::string& name, const std::string& text,
                   const std::vector<std::string>& parts, bool positions = false) {
    write_text(dir / name, text);
    const std::string path = (dir / name).string();
    std::vector<std::string> all = parts;
    all.insert(all.begin(), name);
    if (positions)
      expect_error([&] { io::dump_positions(io::read_dump_frame(path)); }, all);
    else
      expect_error([&] { io::read_dump_frame(path); }, all);
  };
  const std::string good = frame(0, "id x y z", {"1 0 0 0", "2 1 1 1", "3 2 2 2"});
  // Truncated frame: the file ends inside the atom lines.
  check("trunc.dump", good.substr(0, good.size() - 8),
        {"trunc.dump:11", "2 of 3 atom lines", "truncated"});
  // Truncated in the header.
  check("trunc2.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n", {"truncated"});
  check("nocoord.dump", frame(0, "id type x y", {"1 1 0 0"}),
        {"nocoord.dump:9", "no complete coordinate columns"}, true);
  check("nan.dump", frame(0, "id x y z", {"1 0 0 0", "2 nan 1 1"}),
        {"nan.dump:11", "non-finite", "column x"});
  check("inf.dump", frame(0, "id x y z", {"1 0 0 -inf"}),
        {"inf.dump:10", "non-finite", "column z"});
  check("zero.dump", frame(0, "id x y z", {}), {"zero.dump:4", "zero atoms"});
  check("cols.dump", frame(0, "id x y z", {"1 0 0 0", "2 1 1"}),
        {"cols.dump:11", "expected 4 columns, found 3"});
  check("more.dump", frame(0, "id x y z", {"1 0 0 0 9"}), {"more.dump:10", "found more"});
  check("num.dump", frame(0, "id x y z", {"1 0 0x1 0"}),
        {"num.dump:10", "bad number \"0x1\"", "column y"});
  check("id.dump", frame(0, "id x y z", {"1.5 0 0 0"}), {"id.dump:10", "bad atom id"});
  check("noid.dump", frame(0, "x y z", {"0 0 0"}), {"noid.dump:9", "no id column"});
  check("dup.dump", frame(0, "id x y z", {"1 0 0 0", "1 1 1 1"}),
        {"dup.dump:11", "duplicate atom id 1"}, true);
  check("dupcol.dump", frame(0, "id x x z", {"1 0 0 0"}), {"dupcol.dump:9", "appears twice"});
  check("item.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER ATOMS\n1\n",
        {"item.dump:3", "NUMBER OF ATOMS"});
  check("box.dump",
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 z\n0 1\n",
        {"box.dump:7", "bad box bounds"});
  check("blank.dump", good + "\n" + good, {"blank.dump:13", "blank line"});
  // Issue 9 section 6: hi < lo was reported at the z bounds line whichever dimension it was.
  check("inverted.dump",
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n5 1\n0 10\n0 10\n"
        "ITEM: ATOMS id x y z\n1 0 0 0\n",
        {"inverted.dump:6: box dimension x has hi < lo"});
  check(
      "inverted_y.dump",
      "ITEM: UNITS\nmetal\nITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
      "0 1\n10 0\n0 10\nITEM: ATOMS id x y z\n1 0 0 0\n",
      {"inverted_y.dump:9: box dimension y has hi < lo"});
  // Issue 23: a periodic dimension of zero length was measured as NaN heights; a shrink-wrapped
  // one may be flat (a flat sheet's z).
  check("flat_periodic.dump",
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp ss\n0 10\n3 3\n0 0\n"
        "ITEM: ATOMS id x y z\n1 0 3 0\n",
        {"flat_periodic.dump:7: box dimension y is periodic (pp) and has zero length"});
  // Unsorted ids: the duplicate is cited at its second row, with the first.
  check("dup_unsorted.dump", frame(0, "id x y z", {"5 0 0 0", "2 1 1 1", "5 2 2 2", "1 0 0 1"}),
        {"dup_unsorted.dump:12: duplicate atom id 5 (first at line 10)"}, true);
  // A header declaring 1e12 atoms in a small file fails at the end of the file, before the rows
  // are allocated.
  check("huge.dump",
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000\nITEM: BOX BOUNDS pp pp pp\n0 1\n"
        "0 1\n0 1\nITEM: ATOMS id x y z\n1 0 0 0\n",
        {"huge.dump:10", "1 of 1000000000000 atom lines", "truncated"});
  expect_error([&] { io::read_dump_frame("/dev/zero"); },
               {"/dev/zero: is a device, not a regular file (expected a LAMMPS dump file)"});
  check("empty.dump", "", {"no frames"});
  check("garbage.dump", "hello\n", {"garbage.dump:1", "expected \"ITEM: TIMESTEP\""});
  io::DumpReadOptions opt;
  opt.frame = 5;
  write_text(dir / "f.dump", good);
  expect_error([&] { io::read_dump_frame((dir / "f.dump").string(), opt); },
               {"frame = 5", "1 frame(s)"});
  expect_error([&] { io::read_dump_frame((dir / "missing.dump").string()); },
               {"missing.dump", "cannot open"});
}

}  // namespace
}  // namespace delam::test
