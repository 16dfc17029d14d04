// delam's H5MD writer and reader: round trip, layout details (checked through the generic HDF5
// layer), atomic output and refusal of unknown formats.
#include "delam/io/h5md.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>

#include "delam/common/error.hpp"
#include "delam/io/hdf5.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

io::H5mdHeader header(std::size_t n, bool periodic) {
  io::H5mdHeader h;
  h.creator_version = "0.1.0-test";
  for (std::size_t i = 0; i < n; ++i) h.ids.push_back(static_cast<std::int64_t>(i + 1));
  h.box.periodic_xy = periodic;
  h.box.lx = 50;
  h.box.ly = 43.3;
  h.scenario_toml = "schema = 1\nname = \"t\"\n";
  h.model = "coarse";
  h.extra["integrator"] = "damped";
  return h;
}

std::vector<Vec3> frame_positions(std::size_t n, double t) {
  std::vector<Vec3> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(i);
    x[i] = {d, 2.0 * d + t, t};
  }
  return x;
}

TEST(H5md, RoundTripFramesStressObservablesAndLayout) {
  TempDir dir("delam-h5md");
  const fs::path path = dir / "traj.h5md";
  const std::size_t n = 7;
  {
    io::H5mdWriter w(path, header(n, true));
    for (int f = 0; f < 3; ++f) {
      const auto x = frame_positions(n, f);
      w.append_position(f * 10000, f * 5.0, x.data());
      w.append_velocity(f * 10000, f * 5.0, x.data());
      w.append_observable("energy_bond", f * 10000, f * 5.0, 1.5 * f, "eV");
      w.append_observable("max_displacement", f * 10000, f * 5.0, 0.1 / (f + 1), "angstrom");
      EXPECT_FALSE(fs::exists(path)) << "file must not appear before close()";
    }
    std::vector<std::array<double, 6>> s(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = static_cast<double>(i);
      s[i] = {d, 2, 3, 4, 5, -6.0 * d};
    }
    w.write_stress(20000, 10.0, s.data());
    w.close();
  }
  ASSERT_TRUE(fs::exists(path));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();

  const io::H5mdFrame last = io::read_h5md_frame(path);
  EXPECT_EQ(last.frames, 3);
  EXPECT_EQ(last.frame, 2);
  EXPECT_EQ(last.step, 20000);
  EXPECT_DOUBLE_EQ(last.time_ps, 10.0);
  EXPECT_EQ(last.model, "coarse");
  EXPECT_EQ(last.creator_version, "0.1.0-test");
  EXPECT_EQ(last.scenario_toml, "schema = 1\nname = \"t\"\n");
  EXPECT_TRUE(last.box.periodic_xy);
  EXPECT_DOUBLE_EQ(last.box.lx, 50);
  EXPECT_DOUBLE_EQ(last.box.lz_vacuum, 2000);
  ASSERT_EQ(last.x.size(), n);
  EXPECT_EQ(last.x[3], (Vec3{3, 8, 2}));
  ASSERT_EQ(last.stress.size(), n);
  EXPECT_EQ(last.stress_step, 20000);
  EXPECT_DOUBLE_EQ(last.stress[4][5], -24);
  const io::H5mdFrame first = io::read_h5md_frame(path, 0);
  EXPECT_EQ(first.step, 0);
  EXPECT_EQ(first.x[3], (Vec3{3, 6, 0}));
  EXPECT_TRUE(first.stress.empty()) << "no stress frame at step 0";

  io::h5::Node f = io::h5::open_file(path);
  EXPECT_EQ(f.attr_ints("version", "h5md"), (std::vector<std::int64_t>{1, 1}));
  EXPECT_EQ(f.attr_string("name", "h5md/author"), "delam");
  EXPECT_EQ(f.attr_string("name", "h5md/creator"), "delam");
  EXPECT_EQ(f.attr_strings("boundary", "particles/sheet/box"),
            (std::vector<std::string>{"periodic", "periodic", "periodic"}));
  EXPECT_EQ(f.attr_strings("delam_boundary", "particles/sheet/box"),
            (std::vector<std::string>{"periodic", "periodic", "none"}));
  EXPECT_EQ(f.attr_ints("dimension", "particles/sheet/box"), (std::vector<std::int64_t>{3}));
  std::vector<std::uint64_t> dims;
  f.read_doubles("particles/sheet/position/value", &dims);
  EXPECT_EQ(dims, (std::vector<std::uint64_t>{3, n, 3}));
  const auto edges = f.read_doubles("particles/sheet/box/edges/value", &dims);
  EXPECT_EQ(dims, (std::vector<std::uint64_t>{3, 3, 3}));
  EXPECT_EQ(edges[9 + 4], 43.3);
  // H5MD 1.1 (box): time-dependent edges' step and time "must" be hard links to the position's.
  EXPECT_TRUE(f.same_object("particles/sheet/box/edges/step", "particles/sheet/position/step"));
  EXPECT_TRUE(f.same_object("particles/sheet/box/edges/time", "particles/sheet/position/time"));
  EXPECT_FALSE(f.same_object("particles/sheet/velocity/step", "particles/sheet/position/step"));
  EXPECT_EQ(f.read_ints("particles/sheet/box/edges/step"),
            (std::vector<std::int64_t>{0, 10000, 20000}));
  EXPECT_EQ(f.attr_string("unit", "particles/sheet/box/edges/value"), "angstrom");
  f.read_doubles("particles/sheet/stress/value", &dims);
  EXPECT_EQ(dims, (std::vector<std::uint64_t>{1, n, 6}));
  EXPECT_EQ(f.attr_string("unit", "particles/sheet/position/value"), "angstrom");
  EXPECT_EQ(f.attr_string("unit", "particles/sheet/position/time"), "ps");
  EXPECT_EQ(f.attr_string("unit", "particles/sheet/velocity/value"), "Angstrom ps-1");
  EXPECT_EQ(f.attr_string("unit", "particles/sheet/stress/value"), "bar angstrom3");
  EXPECT_EQ(f.attr_string("unit", "observables/energy_bond/value"), "eV");
  EXPECT_EQ(f.read_doubles("observables/energy_bond/value"), (std::vector<double>{0, 1.5, 3}));
  EXPECT_EQ(f.read_ints("particles/sheet/position/step"),
            (std::vector<std::int64_t>{0, 10000, 20000}));
  EXPECT_EQ(f.attr_string("format", "parameters/delam"), "delam-h5md");
  EXPECT_EQ(f.attr_ints("format_version", "parameters/delam"), (std::vector<std::int64_t>{1}));
  EXPECT_EQ(f.attr_string("integrator", "parameters/delam"), "damped");
}

// Issue 9 section 3: a dataset whose header declares more than the file stores is refused
// before a buffer is allocated for it (1e12 ids used to end in std::bad_alloc).
TEST(H5md, DeclaredSizesBeyondTheStoredBytesAreRefused) {
  TempDir dir("delam-h5md");
  // An extendible dataset declared with 1e12 elements, none written: nothing of it is stored.
  {
    const hid_t file =
        H5Fcreate((dir / "huge.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[1] = {1000000000000ull}, maxdims[1] = {H5S_UNLIMITED}, chunk[1] = {1024};
    const hid_t space = H5Screate_simple(1, dims, maxdims);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, chunk);
    const hid_t d = H5Dcreate2(file, "ids", H5T_STD_I64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(file);
  }
  io::h5::Node r = io::h5::open_file(dir / "huge.h5");
  try {
    r.read_ints("ids");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/ids declares 1000000000000 elements"), std::string::npos)
        << e.what();
  }
}

TEST(H5md, OpenSheetHasNoEdges) {
  TempDir dir("delam-h5md");
  const fs::path path = dir / "open.h5md";
  io::H5mdWriter w(path, header(4, false));
  const auto x = frame_positions(4, 1);
  w.append_position(5, 0.0025, x.data());
  w.close();
  io::h5::Node f = io::h5::open_file(path);
  EXPECT_EQ(f.attr_strings("boundary", "particles/sheet/box"),
            (std::vector<std::string>{"none", "none", "none"}));
  EXPECT_FALSE(f.exists("particles/sheet/box/edges"));
  EXPECT_FALSE(io::read_h5md_frame(path).box.periodic_xy);
}

TEST(H5md, UnclosedWriterLeavesNothingAndBadUseIsAnError) {
  TempDir dir("delam-h5md");
  const fs::path path = dir / "crash.h5md";
  {
    io::H5mdWriter w(path, header(3, false));
    const auto x = frame_positions(3, 0);
    w.append_position(10, 0, x.data());
    EXPECT_THROW(w.append_position(5, 0, x.data()), Error) << "steps must not decrease";
  }
  EXPECT_TRUE(fs::is_empty(dir.path()))
      << "a writer destroyed without close() must remove its temporary";
  {
    io::H5mdWriter w(path, header(3, false));
    EXPECT_THROW(w.close(), Error) << "no position frame";
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(H5md, ReaderRefusesOtherFilesAndVersions) {
  TempDir dir("delam-h5md");
  write_text(dir / "text.h5md", "not hdf5");
  EXPECT_THROW(io::read_h5md_frame(dir / "text.h5md"), InputError);
  {
    io::h5::Node f = io::h5::create_file(dir / "plain.h5");
    f.create_group("data");
  }
  try {
    io::read_h5md_frame(dir / "plain.h5");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not an H5MD file"), std::string::npos) << e.what();
  }
  const fs::path path = dir / "v2.h5md";
  {
    io::H5mdWriter w(path, header(2, false));
    const auto x = frame_positions(2, 0);
    w.append_position(0, 0, x.data());
    w.close();
  }
  {
    // Re-open read-write through the C++ layer is not offered; rewrite the attribute with a fresh
    // file.
    io::h5::Node f = io::h5::create_file(dir / "v2b.h5md");
    io::h5::Node meta = f.create_group("h5md");
    meta.attr("version", std::vector<std::int64_t>{1, 1});
    io::h5::Node p = f.create_group("parameters/delam");
    p.attr("format", std::string_view("delam-h5md"));
    p.attr("format_version", std::int64_t{2});
  }
  try {
    io::read_h5md_frame(dir / "v2b.h5md");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format_version = 2"), std::string::npos) << e.what();
  }
  try {
    io::read_h5md_frame(path, 3);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame = 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace delam::test
