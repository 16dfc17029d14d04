// delam's LAMMPS dump and data readers on files the real LAMMPS wrote, against the known
// positions, MDAnalysis (LAMMPSDUMP reader) and ase (lammps-dump-text): several column orders,
// every coordinate style with and without image flags, orthogonal and triclinic boxes, several
// frames, unsorted atoms, and data files in atom styles atomic, molecular and full.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "delam/io/lammps_data.hpp"
#include "delam/io/lammps_dump.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kDt = 0.001;             // metal units default timestep, ps
const Vec3 kVelocity{0.5, -0.25, 0.125};  // A/ps, every atom

struct Truth {
  io::DataBox box;
  std::vector<Vec3> unwrapped;  ///< id order (id = index + 1), at step 0
};

/// A wavy sheet of n atoms with random image flags, shuffled ids, written as a data file.
Truth write_sheet_data(const fs::path& file, int n, bool triclinic, io::AtomStyle style) {
  std::mt19937_64 rng(11 + n + triclinic);
  std::uniform_real_distribution<double> u(0, 1);
  io::LammpsData d;
  d.title = "delam reader xval sheet";
  d.style = style;
  d.box.lo = {-13.3, -7.1, triclinic ? -20.0 : -25.0};
  d.box.hi = {31.7, 29.9, 25.0};
  if (triclinic) {
    d.box.triclinic = true;
    d.box.xy = 4.5;
    d.box.xz = -2.0;
    d.box.yz = 1.25;
  }
  d.masses = {12.011, 28.0855};
  d.atom_types = 2;
  Truth t;
  t.box = d.box;
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 1);
  std::shuffle(order.begin(), order.end(), rng);
  t.unwrapped.resize(static_cast<std::size_t>(n));
  const Vec3 A{d.box.hi.x - d.box.lo.x, 0, 0}, B{d.box.xy, d.box.hi.y - d.box.lo.y, 0},
      C{d.box.xz, d.box.yz, d.box.hi.z - d.box.lo.z};
  for (int id : order) {
    io::DataAtom a;
    a.id = id;
    a.type = 1 + id % 2;
    a.molecule = 1 + id % 3;
    a.charge = 0.1 * (id % 5);
    // Fractional coordinates inside the box, a smooth height.
    const double sa = 0.02 + 0.96 * u(rng), sb = 0.02 + 0.96 * u(rng);
    const double sc = 0.5 + 0.1 * std::sin(6.0 * sa) * std::cos(4.0 * sb);
    a.x = d.box.lo + sa * A + sb * B + sc * C;
    a.image = {static_cast<int>(std::floor(3 * u(rng))) - 1,
               static_cast<int>(std::floor(3 * u(rng))) - 1,
               triclinic ? static_cast<int>(std::floor(3 * u(rng))) - 1 : 0};
    t.unwrapped[static_cast<std::size_t>(id - 1)] = io::unwrapped_position(d.box, a);
    d.atoms.push_back(a);
  }
  write_text(file, io::format_lammps_data(d));
  return t;
}

struct DumpCase {
  std::string file, columns;
  bool wrapped;                ///< positions come back wrapped (no image information)
  std::string mda_convention;  ///< MDAnalysis lammps_coordinate_convention
  bool mda_unwrap;             ///< MDAnalysis unwrap_images
  bool scaled;
  bool images;
};

std::vector<DumpCase> dump_cases(const std::string& tag) {
  return {
      {tag + "_x.dump", "id type x y z", true, "unscaled", false, false, false},
      {tag + "_order.dump", "z iz y type ix x iy id", false, "unscaled", true, false, true},
      {tag + "_xs.dump", "id type xs ys zs", true, "scaled", false, true, false},
      {tag + "_xu.dump", "type xu id zu yu", false, "unwrapped", false, false, false},
      {tag + "_xsu.dump", "id type xsu ysu zsu", false, "scaled_unwrapped", false, true, false},
      {tag + "_xsimg.dump", "id ix iy iz type xs ys zs", false, "scaled", true, true, true},
  };
}

std::string deck(const std::string& data, const std::string& tag, bool triclinic) {
  std::string s = fmt::format(
      "units metal\natom_style atomic\nboundary p p {}\nread_data {}\npair_style zero "
      "3.0\npair_coeff * *\n"
      "velocity all set {} {} {}\nfix move all nve\n",
      triclinic ? "p" : "f", data, kVelocity.x, kVelocity.y, kVelocity.z);
  int k = 0;
  for (const DumpCase& c : dump_cases(tag)) {
    s += fmt::format("dump d{0} all custom 1 {1} {2}\ndump_modify d{0} format float %.15g\n", k,
                     c.file, c.columns);
    ++k;
  }
  // LAMMPS' default number format (what users' dumps look like).
  s += fmt::format("dump ddef all custom 2 {}_default.dump id type x y z ix iy iz\n", tag);
  s += "run 2\n";
  return s;
}

/// (theirs - ours) must be the same vector for every atom; returns it.
Vec3 constant_offset(const std::vector<Vec3>& ours, const json& theirs, double tol,
                     const std::string& what) {
  const auto& pos = theirs.at("positions");
  EXPECT_EQ(pos.size(), ours.size()) << what;
  Vec3 first{pos[0][0].get<double>() - ours[0].x, pos[0][1].get<double>() - ours[0].y,
             pos[0][2].get<double>() - ours[0].z};
  double worst = 0;
  for (std::size_t i = 0; i < std::min(pos.size(), ours.size()); ++i) {
    const Vec3 d{pos[i][0].get<double>() - ours[i].x, pos[i][1].get<double>() - ours[i].y,
                 pos[i][2].get<double>() - ours[i].z};
    worst = std::max(worst, norm(d - first));
  }
  EXPECT_LT(worst, tol) << what << ": positions differ by more than a constant shift";
  return first;
}

/// Wrap a position into the (possibly triclinic) periodic box, in its periodic dimensions.
Vec3 wrap(const io::DataBox& b, Vec3 p, bool periodic_z) {
  const double Lx = b.hi.x - b.lo.x, Ly = b.hi.y - b.lo.y, Lz = b.hi.z - b.lo.z;
  if (periodic_z) {
    const double n = std::floor((p.z - b.lo.z) / Lz);
    p.z -= n * Lz;
    p.y -= n * b.yz;
    p.x -= n * b.xz;
  }
  const double ny = std::floor((p.y - b.lo.y) / Ly);
  p.y -= ny * Ly;
  p.x -= ny * b.xy;
  p.x -= Lx * std::floor((p.x - b.lo.x) / Lx);
  return p;
}

void check_box(const std::string& tag, bool triclinic, const fs::path& dir) {
  const Truth truth =
      write_sheet_data(dir / (tag + ".data"), 180, triclinic, io::AtomStyle::atomic);
  write_text(dir / ("in." + tag), deck(tag + ".data", tag, triclinic));
  const CommandOutput out = run_lammps(dir, "in." + tag, {"-log", "none"});
  ASSERT_TRUE(out.result.ok());

  // MDAnalysis 2.4.2 unwraps images with the orthogonal lengths and adds them to *scaled*
  // coordinates before scaling; ase ignores images. Those readers are compared on the wrapped
  // coordinates (delam reading the coordinate columns only).
  auto mda_unwraps = [&](const DumpCase& c) { return c.images && !c.scaled && !triclinic; };
  json spec = json::array();
  for (const DumpCase& c : dump_cases(tag)) {
    spec.push_back({{"file", (dir / c.file).string()},
                    {"reader", "mdanalysis"},
                    {"convention", c.mda_convention},
                    {"unwrap", mda_unwraps(c)},
                    {"frame", -1},
                    {"case", c.file},
                    {"unwrapped", mda_unwraps(c)}});
    spec.push_back({{"file", (dir / c.file).string()},
                    {"reader", "ase"},
                    {"frame", -1},
                    {"case", c.file},
                    {"unwrapped", false}});
  }
  write_text(dir / (tag + "_spec.json"), spec.dump());
  const CommandOutput py =
      run_command({"/usr/bin/python3", DELAM_SOURCE_DIR "/tests/io/xval/reference_readers.py",
                   (dir / (tag + "_spec.json")).string(), (dir / (tag + "_ref.json")).string()});
  ASSERT_TRUE(py.result.ok()) << py.output;
  const json ref = json::parse(read_text(dir / (tag + "_ref.json")));
  ASSERT_EQ(ref.size(), spec.size());

  const double t_end = 2 * kDt;
  std::map<std::string, std::vector<Vec3>> ours, ours_wrapped;
  for (const DumpCase& c : dump_cases(tag)) {
    for (std::int64_t frame : {0, 1, -1}) {
      io::DumpReadOptions opt;
      opt.frame = frame;
      const io::DumpFrame f = io::read_dump_frame((dir / c.file).string(), opt);
      EXPECT_EQ(f.timestep, frame < 0 ? 2 : frame) << c.file;
      EXPECT_EQ(f.box.triclinic, triclinic);
      EXPECT_NEAR(f.box.lo.x, truth.box.lo.x, 1e-9) << c.file;
      EXPECT_NEAR(f.box.hi.y, truth.box.hi.y, 1e-9) << c.file;
      EXPECT_NEAR(f.box.xy, truth.box.xy, 1e-12) << c.file;
      EXPECT_FALSE(std::is_sorted(f.ids.begin(), f.ids.end()))
          << c.file << ": LAMMPS should write them unsorted";
      const io::DumpPositions p = io::dump_positions(f);
      ASSERT_EQ(p.ids.size(), truth.unwrapped.size());
      const double t = frame < 0 ? t_end : static_cast<double>(frame) * kDt;
      double worst = 0;
      for (std::size_t i = 0; i < p.ids.size(); ++i) {
        ASSERT_EQ(p.ids[i], static_cast<std::int64_t>(i + 1));
        Vec3 expect = truth.unwrapped[i] + t * kVelocity;
        Vec3 got = p.x[i];
        if (c.wrapped) {
          expect = wrap(truth.box, expect, triclinic);
          got = wrap(truth.box, got, triclinic);
        }
        worst = std::max(worst, norm(got - expect));
      }
      EXPECT_LT(worst, 1e-9) << c.file << " frame " << frame << " (" << io::to_string(p.style)
                             << ")";
      if (frame == -1) {
        ours[c.file] = p.x;
        const char* coords[4][3] = {
            {"x", "y", "z"}, {"xs", "ys", "zs"}, {"xu", "yu", "zu"}, {"xsu", "ysu", "zsu"}};
        for (auto& triple : coords)
          if (io::column_index(f, triple[0]) >= 0) opt.columns = {triple[0], triple[1], triple[2]};
        ours_wrapped[c.file] =
            io::dump_positions(io::read_dump_frame((dir / c.file).string(), opt)).x;
      }
    }
  }
  // LAMMPS' default "%g" format: 6 significant digits.
  {
    const io::DumpPositions p =
        io::dump_positions(io::read_dump_frame((dir / (tag + "_default.dump")).string()));
    EXPECT_EQ(p.style, io::CoordinateStyle::wrapped_images);
    double worst = 0;
    for (std::size_t i = 0; i < p.x.size(); ++i)
      worst = std::max(worst, norm(p.x[i] - (truth.unwrapped[i] + t_end * kVelocity)));
    EXPECT_LT(worst, 2e-3) << "positions at %g precision";
  }

  // The lower bound MDAnalysis subtracts (orthogonal: xlo; triclinic: the box xlo, not the bound).
  const Vec3 lo = truth.box.lo;
  // ase's cell displacement (construct_cell): bound - min(0, tilts).
  const double xlo_bound =
      truth.box.lo.x + std::min({0.0, truth.box.xy, truth.box.xz, truth.box.xy + truth.box.xz});
  const Vec3 ase_disp{xlo_bound - std::min(0.0, truth.box.xy) - std::min(0.0, truth.box.xz),
                      truth.box.lo.y + std::min(0.0, truth.box.yz) - std::min(0.0, truth.box.yz),
                      truth.box.lo.z};
  for (std::size_t k = 0; k < spec.size(); ++k) {
    const std::string file = spec[k]["case"];
    const std::string reader = spec[k]["reader"];
    const std::vector<Vec3>& mine =
        spec[k]["unwrapped"].get<bool>() ? ours[file] : ours_wrapped[file];
    bool scaled = false;
    for (const DumpCase& d : dump_cases(tag))
      if (d.file == file) scaled = d.scaled;
    EXPECT_EQ(ref[k]["ids"].size(), mine.size());
    const double tol = reader == "mdanalysis" ? 2e-4 : 1e-9;  // MDAnalysis keeps float32
    const Vec3 off = constant_offset(mine, ref[k], tol, reader + " " + file);
    Vec3 expect{0, 0, 0};
    if (reader == "mdanalysis") {
      // MDAnalysis >= 2.4 translates the box to the origin; for scaled coordinates 2.4.2 maps
      // s -> s L first and subtracts the lower bound again (documented in docs/compare.md).
      expect = scaled ? -2.0 * lo : -1.0 * lo;
    } else if (scaled) {
      expect =
          -1.0 * ase_disp;  // ase builds scaled positions from the cell without its displacement
    }
    EXPECT_LT(norm(off - expect), tol * 10)
        << reader << " " << file << ": offset (" << off.x << ", " << off.y << ", " << off.z
        << "), expected (" << expect.x << ", " << expect.y << ", " << expect.z << ")";
  }
}

TEST(ReadersXval, OrthogonalDumpsAgreeWithLammpsMdanalysisAndAse) {
  TempDir dir("delam-xval-readers");
  check_box("ortho", false, dir.path());
}

TEST(ReadersXval, TriclinicDumpsAgreeWithLammpsMdanalysisAndAse) {
  TempDir dir("delam-xval-readers");
  check_box("tri", true, dir.path());
}

TEST(ReadersXval, DataFilesWrittenByLammpsInEveryAtomStyle) {
  TempDir dir("delam-xval-readers");
  // Each style's data file is written by us, read and written back by LAMMPS, then read by delam.
  Truth truth;
  std::string deck;
  for (io::AtomStyle style :
       {io::AtomStyle::atomic, io::AtomStyle::molecular, io::AtomStyle::full}) {
    const std::string name = io::to_string(style);
    truth = write_sheet_data(dir / ("in_" + name + ".data"), 120, true, style);
    deck += fmt::format(
        "clear\nunits metal\natom_style {0}\nboundary p p p\nread_data in_{0}.data\n"
        "write_data out_{0}.data\n",
        name);
  }
  write_text(dir / "in.data_styles", deck);
  const CommandOutput out = run_lammps(dir.path(), "in.data_styles", {"-log", "none"});
  ASSERT_TRUE(out.result.ok());
  for (const char* style : {"atomic", "molecular", "full"}) {
    const io::LammpsData d = io::read_lammps_data(dir / fmt::format("out_{}.data", style));
    EXPECT_EQ(io::to_string(d.style), std::string(style));
    ASSERT_EQ(d.atoms.size(), truth.unwrapped.size());
    EXPECT_TRUE(d.box.triclinic);
    double worst = 0;
    for (const io::DataAtom& a : d.atoms) {
      EXPECT_GT(a.line, 10);
      worst = std::max(worst, norm(io::unwrapped_position(d.box, a) -
                                   truth.unwrapped[static_cast<std::size_t>(a.id - 1)]));
    }
    EXPECT_LT(worst, 1e-9) << style;
  }
}

}  // namespace
}  // namespace delam::test
