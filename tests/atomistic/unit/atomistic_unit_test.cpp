// Atomistic setups without LAMMPS: the [atomistic] scenario table, the graphene and Si geometry,
// the derived Tersoff file, the deck text and the run monitor.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "delam/atomistic/commands.hpp"
#include "delam/atomistic/deck.hpp"
#include "delam/atomistic/run_monitor.hpp"
#include "delam/atomistic/setup.hpp"
#include "delam/common/error.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::test {
namespace {

using atomistic::AtomisticSetup;
using scenario::AtomisticModel;

std::string scenario_text(
    const std::string& boundary, const std::string& atomistic, double size = 5.0,
    const std::string& particles = "[[particles]]\ncenter_nm = [0.8, 0.0]\ndiameter_nm = 0.6\n") {
  return fmt::format(
      "schema = 1\nname = \"unit\"\n[sheet]\nsize_nm = [{0}, {0}]\nboundary = \"{1}\"\n{2}"
      "[coarse]\nedge_band_nm = 1.0\n{3}",
      size, boundary, particles, atomistic);
}

scenario::Scenario parse(const std::string& text) {
  return scenario::parse_scenario(text, "unit.toml");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(AtomisticScenario, DefaultsAreThePaperValues) {
  const auto s = parse(scenario_text("open", ""));
  const auto& a = s.atomistic;
  EXPECT_EQ(a.model, AtomisticModel::lj_wall);
  EXPECT_DOUBLE_EQ(a.bond_length, 1.39675);
  EXPECT_DOUBLE_EQ(a.particle_rotation_deg, 0.0);  // no hidden rotation; paper inputs set 10
  EXPECT_DOUBLE_EQ(a.lj.epsilon, 0.04);
  EXPECT_DOUBLE_EQ(a.lj.sigma, 1.0);
  EXPECT_DOUBLE_EQ(a.lj.cutoff, 25.0);
  EXPECT_DOUBLE_EQ(a.silicon.lattice, 5.431);
  EXPECT_DOUBLE_EQ(a.protocol.temperature, 300.0);
  EXPECT_DOUBLE_EQ(a.protocol.thermostat_tau, 0.1);
  EXPECT_DOUBLE_EQ(a.protocol.timestep, 0.001);
  EXPECT_DOUBLE_EQ(a.protocol.contact_distance, 2.0);  // 2 sigma
  const auto b = parse(scenario_text("open", "[atomistic]\nmodel = \"B\"\n"));
  EXPECT_EQ(b.atomistic.model, AtomisticModel::silicon);
  EXPECT_DOUBLE_EQ(b.atomistic.protocol.contact_distance, 3.0);
}

TEST(AtomisticScenario, OverridesAreRead) {
  const auto s =
      parse(scenario_text("open",
                          "[atomistic]\nparticle_rotation_deg = 0\n[atomistic.lj]\nepsilon = 0.05\n"
                          "sigma = 1.2\ncutoff = 10\n[atomistic.protocol]\nseed = 7\n"));
  EXPECT_DOUBLE_EQ(s.atomistic.lj.epsilon, 0.05);
  EXPECT_DOUBLE_EQ(s.atomistic.lj.sigma, 1.2);
  EXPECT_DOUBLE_EQ(s.atomistic.lj.cutoff, 10.0);
  EXPECT_DOUBLE_EQ(s.atomistic.protocol.contact_distance, 2.4);
  EXPECT_EQ(s.atomistic.protocol.seed, 7);
  EXPECT_DOUBLE_EQ(s.atomistic.particle_rotation_deg, 0.0);
}

TEST(AtomisticScenario, BadValuesNameFileLineKeyAndValue) {
  EXPECT_EQ(error_of(scenario_text("open", "[atomistic]\nmodel = \"C\"\n")),
            "unit.toml:12: atomistic.model = \"C\": expected one of \"A\" | \"B\"");
  EXPECT_EQ(error_of(scenario_text("open", "[atomistic]\nmodle = \"A\"\n")),
            "unit.toml:12: atomistic.modle = \"A\": unknown key");
  EXPECT_EQ(error_of(scenario_text("open", "[atomistic.lj]\nsigma = -1\n")),
            "unit.toml:12: atomistic.lj.sigma = -1: must be positive");
  EXPECT_NE(
      error_of(scenario_text("open", "[atomistic]\nmodel = \"B\"\n[atomistic.lj]\nsigma = 1\n"))
          .find("[atomistic.lj] applies to model \"A\" only"),
      std::string::npos);
  EXPECT_NE(error_of(scenario_text("open", "[atomistic.protocol]\ncontact_fraction = 1.5\n"))
                .find("must be at most 1"),
            std::string::npos);
  EXPECT_NE(error_of(scenario_text("open", "[atomistic.protocol]\ncheck_interval = 0\n"))
                .find("check_interval = 0"),
            std::string::npos);
}

TEST(AtomisticScenario, RotatedParticleOffTheSheetIsRejected) {
  // 4.9 nm from the centre along x: on the 10 nm sheet, but rotated by 45 deg its footprint leaves
  // it
  const std::string particle = "[[particles]]\ncenter_nm = [4.3, 3.0]\ndiameter_nm = 0.6\n";
  EXPECT_NO_THROW(parse(scenario_text("open", "", 10.0, particle)));
  const std::string e =
      error_of(scenario_text("open", "[atomistic]\nparticle_rotation_deg = 45\n", 10.0, particle));
  EXPECT_EQ(e.rfind("unit.toml:7: particles[0].center_nm = ", 0), 0u) << e;
  EXPECT_NE(e.find("off the sheet"), std::string::npos) << e;
}

/// Neighbours of each sheet atom within `cut` (minimum image when periodic).
std::vector<std::vector<double>> sheet_neighbour_distances(const AtomisticSetup& set, double cut) {
  const double lx = set.lattice.size_x(), ly = set.lattice.size_y();
  std::vector<std::vector<double>> out(static_cast<std::size_t>(set.sheet_atoms));
  for (std::int64_t i = 0; i < set.sheet_atoms; ++i)
    for (std::int64_t j = 0; j < set.sheet_atoms; ++j) {
      if (i == j) continue;
      Vec3 d = set.x[static_cast<std::size_t>(i)] - set.x[static_cast<std::size_t>(j)];
      if (set.periodic) {
        d.x -= lx * std::round(d.x / lx);
        d.y -= ly * std::round(d.y / ly);
      }
      const double r = norm(d);
      if (r < cut) out[static_cast<std::size_t>(i)].push_back(r);
    }
  return out;
}

TEST(GrapheneSheet, PeriodicLatticeHasThreeBondsOfLengthDPerAtom) {
  const auto s = parse(scenario_text("periodic", "", 3.0, ""));
  const AtomisticSetup set = atomistic::build_setup(s);
  EXPECT_EQ(set.lattice.nx, 7);   // round(30 / 3d)
  EXPECT_EQ(set.lattice.ny, 12);  // round(30 / sqrt(3) d)
  EXPECT_EQ(set.sheet_atoms, 4 * 7 * 12);
  EXPECT_DOUBLE_EQ(set.lattice.size_x(), 7 * 3 * 1.39675);
  const auto nb = sheet_neighbour_distances(set, 1.2 * 1.39675);
  for (const auto& n : nb) {
    ASSERT_EQ(n.size(), 3u);
    for (double r : n) EXPECT_NEAR(r, 1.39675, 1e-9);
  }
  // every atom inside the box, none on a face; the sheet centred on the origin
  for (std::int64_t i = 0; i < set.sheet_atoms; ++i) {
    const Vec3& p = set.x[static_cast<std::size_t>(i)];
    EXPECT_GT(p.x, set.box_lo.x);
    EXPECT_LT(p.x, set.box_hi.x);
    EXPECT_GT(p.y, set.box_lo.y);
    EXPECT_LT(p.y, set.box_hi.y);
  }
  EXPECT_DOUBLE_EQ(set.box_lo.x, -set.box_hi.x);
  EXPECT_DOUBLE_EQ(set.box_lo.y, -set.box_hi.y);
}

TEST(GrapheneSheet, ArmchairAlongXAndOpenSheetCentred) {
  const auto s = parse(scenario_text("open", "", 4.0, ""));
  const AtomisticSetup set = atomistic::build_setup(s);
  double xlo = 1e9, xhi = -1e9, ylo = 1e9, yhi = -1e9;
  for (std::int64_t i = 0; i < set.sheet_atoms; ++i) {
    const Vec3& p = set.x[static_cast<std::size_t>(i)];
    xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x), ylo = std::min(ylo, p.y),
    yhi = std::max(yhi, p.y);
  }
  EXPECT_NEAR(xlo + xhi, 0.0, 1e-9);
  EXPECT_NEAR(ylo + yhi, 0.0, 1e-9);
  // armchair along x: one bond of every atom is parallel to x, none is parallel to y
  const double d = set.lattice.d;
  int along_x = 0, along_y = 0;
  for (std::int64_t i = 0; i < set.sheet_atoms; ++i)
    for (std::int64_t j = i + 1; j < set.sheet_atoms; ++j) {
      const Vec3 r = set.x[static_cast<std::size_t>(i)] - set.x[static_cast<std::size_t>(j)];
      if (std::abs(norm(r) - d) > 1e-9) continue;
      along_x += std::abs(r.y) < 1e-9;
      along_y += std::abs(r.x) < 1e-9;
    }
  EXPECT_EQ(along_y, 0);
  const int nx = set.lattice.nx, ny = set.lattice.ny;
  EXPECT_EQ(along_x, 2 * nx * ny - 2 * ny);  // two per cell, less those of the dropped edge atoms
  EXPECT_EQ(set.sheet_atoms, 4 * nx * ny - 2 * ny - 2);
  // no one-bond atoms: every atom has 2 (edges) or 3 neighbours at d
  const auto nb = sheet_neighbour_distances(set, 1.2 * d);
  for (const auto& n : nb) {
    EXPECT_GE(n.size(), 2u);
    EXPECT_LE(n.size(), 3u);
  }
}

TEST(Particles, LayoutRotatedAboutTheCentre) {
  const auto s = parse(scenario_text("open", "[atomistic]\nparticle_rotation_deg = 30\n", 5.0));
  const AtomisticSetup set = atomistic::build_setup(s);
  ASSERT_EQ(set.spheres.size(), 1u);
  const double th = 30 * std::numbers::pi / 180;
  EXPECT_NEAR(set.spheres[0].center.x, 8.0 * std::cos(th), 1e-12);
  EXPECT_NEAR(set.spheres[0].center.y, 8.0 * std::sin(th), 1e-12);
  EXPECT_DOUBLE_EQ(set.spheres[0].center.z, 3.0);
  EXPECT_DOUBLE_EQ(set.substrate_top, 6.0);
  EXPECT_DOUBLE_EQ(set.start_height, 6.0 + 25.0 + 1.0);  // top + LJ cutoff + start_gap
}

TEST(Particles, PeriodicImagesReachAcrossTheSeam) {
  // particle 0.3 nm from the +x face: its image at x - Lx reaches the -x side of the box
  const auto s = parse(scenario_text(
      "periodic", "[atomistic]\nparticle_rotation_deg = 0\n[atomistic.lj]\ncutoff = 5.0\n", 5.0,
      "[[particles]]\ncenter_nm = [2.2, 0.0]\ndiameter_nm = 0.6\n"));
  const AtomisticSetup set = atomistic::build_setup(s);
  ASSERT_GE(set.spheres.size(), 2u);
  const double lx = set.lattice.size_x();
  bool found = false;
  for (const auto& sp : set.spheres)
    if (sp.image && sp.shift_x == -1 && sp.shift_y == 0) {
      found = true;
      EXPECT_NEAR(sp.center.x, set.spheres[0].center.x - lx, 1e-12);
    }
  EXPECT_TRUE(found);
}

TEST(Particles, NothingLeftForTheContactCriterionIsRejected) {
  const auto s = parse(scenario_text("open", "[atomistic.protocol]\nparticle_clearance = 40\n", 3.0,
                                     "[[particles]]\ncenter_nm = [0.0, 0.0]\ndiameter_nm = 0.6\n"));
  try {
    atomistic::build_setup(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("atomistic.protocol.particle_clearance = 40"),
              std::string::npos)
        << e.what();
  }
}

TEST(Silicon, DiamondSlabWithTopLayerAtZeroAndCarvedSpheres) {
  const auto s = parse(scenario_text(
      "open",
      "[atomistic]\nmodel = \"B\"\n[atomistic.silicon]\nthickness_nm = 1.0\nmargin_nm = 0.5\n"
      "[atomistic.protocol]\nparticle_clearance = 2.0\n",
      3.0, "[[particles]]\ncenter_nm = [0.0, 0.0]\ndiameter_nm = 1.2\n"));
  const AtomisticSetup set = atomistic::build_setup(s);
  const double a = 5.431, bond = a * std::sqrt(3.0) / 4;
  ASSERT_GT(set.slab_atoms, 0);
  ASSERT_GT(set.particle_atoms, 0);
  EXPECT_EQ(set.atom_count(), set.sheet_atoms + set.slab_atoms + set.particle_atoms);
  double ztop = -1e9, zbottom = 1e9;
  const auto first = static_cast<std::size_t>(set.sheet_atoms);
  const auto slab_end = first + static_cast<std::size_t>(set.slab_atoms);
  for (std::size_t n = first; n < slab_end; ++n) {
    EXPECT_EQ(set.type[n], atomistic::kSiliconType);
    ztop = std::max(ztop, set.x[n].z);
    zbottom = std::min(zbottom, set.x[n].z);
  }
  EXPECT_NEAR(ztop, 0.0, 1e-12);
  EXPECT_GT(zbottom, -10.0);
  EXPECT_LE(zbottom, -10.0 + a / 4 + 1e-9);
  // (001) layers a/4 apart from z = 0 down to the thickness (8 layers in 10 A), 2 atoms per a^2
  // each
  const double area = (set.silicon.xhi - set.silicon.xlo) * (set.silicon.yhi - set.silicon.ylo);
  EXPECT_NEAR(static_cast<double>(set.slab_atoms), 8 * 2 * area / (a * a),
              0.03 * 8 * 2 * area / (a * a));  // edges of a small slab
  // interior atoms have 4 neighbours at a sqrt(3)/4; sphere atoms lie inside the sphere, above z =
  // 0
  const Vec3 c = set.spheres[0].center;
  int interior = 0;
  for (std::size_t n = first; n < set.x.size(); n += 7) {
    const Vec3& p = set.x[n];
    if (n >= slab_end) {
      EXPECT_GT(p.z, 0.0);
      EXPECT_LE(norm(p - c), 6.0 + 1e-9);
    }
    if (p.z > -3 || p.z < -7 || std::abs(p.x) > 8 || std::abs(p.y) > 8) continue;
    int neighbours = 0;
    for (std::size_t m = first; m < set.x.size(); ++m)
      if (m != n && std::abs(norm(set.x[m] - p) - bond) < 1e-9) ++neighbours;
    EXPECT_EQ(neighbours, 4);
    ++interior;
  }
  EXPECT_GT(interior, 5);
  EXPECT_DOUBLE_EQ(set.interaction_range, 2.51);
}

TEST(Silicon, PeriodicBoxFitsTheCrystalWithinMaxStrain) {
  const auto s = parse(scenario_text(
      "periodic", "[atomistic]\nmodel = \"B\"\n[atomistic.silicon]\nthickness_nm = 0.6\n", 20.0,
      ""));
  const AtomisticSetup set = atomistic::build_setup(s);
  EXPECT_LE(std::abs(set.silicon.strain_x), 0.01);
  EXPECT_LE(std::abs(set.silicon.strain_y), 0.01);
  EXPECT_NEAR(set.silicon.cells_x * set.silicon.ax, set.lattice.size_x(), 1e-9);
  EXPECT_NEAR(set.lattice.size_x(), 200.0, 10.0);  // within 5 % of the request
  EXPECT_NEAR(set.lattice.size_y(), 200.0, 10.0);
  // no two Si atoms coincide across the periodic seam
  const double lx = set.lattice.size_x(), ly = set.lattice.size_y();
  std::map<std::tuple<long, long, long>, int> seen;
  for (std::size_t n = static_cast<std::size_t>(set.sheet_atoms); n < set.x.size(); ++n) {
    const Vec3& p = set.x[n];
    auto key =
        std::make_tuple(std::lround(std::fmod(p.x + 10 * lx, lx) * 1e4) % std::lround(lx * 1e4),
                        std::lround(std::fmod(p.y + 10 * ly, ly) * 1e4) % std::lround(ly * 1e4),
                        std::lround(p.z * 1e4));
    EXPECT_EQ(seen[key]++, 0);
  }
}

TEST(Silicon, StrainLimitIsEnforced) {
  const auto s = parse(scenario_text(
      "periodic", "[atomistic]\nmodel = \"B\"\n[atomistic.silicon]\nmax_strain = 1e-6\n", 3.0, ""));
  try {
    atomistic::build_setup(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("atomistic.silicon.max_strain = 1e-06"), std::string::npos)
        << e.what();
  }
}

TEST(Tersoff, DerivedFileZeroesOnlyTheCCCEntrysAandB) {
  const std::string stock = "/usr/share/lammps/potentials/SiC.tersoff";
  const std::string derived = atomistic::derived_tersoff_file(stock);
  auto entries = [](const std::string& text) {
    std::map<std::string, std::vector<double>> out;
    std::istringstream in(text);
    std::vector<std::string> tok;
    for (std::string line; std::getline(in, line);) {
      if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
      std::istringstream w(line);
      for (std::string t; w >> t;) tok.push_back(t);
    }
    for (std::size_t e = 0; e + 17 <= tok.size(); e += 17) {
      std::vector<double> v;
      for (std::size_t k = 3; k < 17; ++k) v.push_back(std::stod(tok[e + k]));
      out[tok[e] + "-" + tok[e + 1] + "-" + tok[e + 2]] = v;
    }
    return out;
  };
  const auto a = entries(read_text(stock)), b = entries(derived);
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), 8u);
  for (const auto& [key, v] : a) {
    ASSERT_TRUE(b.count(key)) << key;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const bool zeroed = key == "C-C-C" && (k == 9 || k == 13);  // B, A
      EXPECT_EQ(b.at(key)[k], zeroed ? 0.0 : v[k]) << key << " value " << k;
    }
  }
  EXPECT_NE(derived.find("CHANGED: the C C C entry has A = B = 0"), std::string::npos);
}

// Issue 9 section 5: a 0-byte (or unreadable, or not-a-potential) CH.airebo used to be copied in
// and the setup marked "generated"; it is refused before anything is written.
TEST(Potentials, EmptyOrBogusAireboFileIsRefusedBeforeGenerating) {
  TempDir dir("delam-potentials");
  const std::string stock = "/usr/share/lammps/potentials/CH.airebo";
  EXPECT_NO_THROW(atomistic::check_airebo_file(stock));
  auto error = [](const std::filesystem::path& f) {
    try {
      atomistic::check_airebo_file(f);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  write_text(dir / "empty.airebo", "");
  EXPECT_EQ(error(dir / "empty.airebo"),
            (dir / "empty.airebo").string() + ": AIREBO potential file is empty (0 bytes)");
  write_text(dir / "comments.airebo", "# nothing\n\n# here\n");
  EXPECT_NE(error(dir / "comments.airebo").find("only comments and blank lines"),
            std::string::npos);
  write_text(dir / "html.airebo", "# saved from a browser\n<html>\n");
  EXPECT_EQ(error(dir / "html.airebo"),
            (dir / "html.airebo").string() +
                ":2: not an AIREBO potential file: expected its first parameter (a number), found "
                "\"<html>\"");
  EXPECT_NE(error(dir.path()).find("is a directory, not a CH.airebo potential file"),
            std::string::npos);

  // Through generate: nothing appears at -o and nothing is marked generated.
  std::filesystem::create_directories(dir / "pots");
  write_text(dir / "pots" / "CH.airebo", "");
  const auto s = parse(scenario_text("open", ""));
  atomistic::GenerateOptions options;
  options.potentials = dir / "pots";
  std::ostringstream report;
  EXPECT_THROW(atomistic::generate(s, dir / "setup", options, report), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "setup"));
  EXPECT_FALSE(std::filesystem::exists(dir / "setup.partial"));
}

// Issue 9 section 10: the data file names its elements in Masses (ase Z_of_type, OVITO, VMD).
TEST(Deck, DataFileMassesNameTheElements) {
  TempDir dir("delam-masses");
  const auto a = parse(scenario_text("open", ""));
  atomistic::write_data_file(dir / "a.data", atomistic::build_setup(a), "t");
  EXPECT_NE(read_text(dir / "a.data").find("\nMasses\n\n1 12.011 # C\n\nAtoms # atomic\n"),
            std::string::npos);
  const auto b = parse(scenario_text("open", "[atomistic]\nmodel = \"B\"\n"));
  atomistic::write_data_file(dir / "b.data", atomistic::build_setup(b), "t");
  EXPECT_NE(read_text(dir / "b.data").find("\nMasses\n\n1 12.011 # C\n2 28.0855 # Si\n"),
            std::string::npos);
}

TEST(Deck, HeadersNameScenarioVersionAndCommand) {
  const auto s = parse(scenario_text("open", ""));
  const AtomisticSetup set = atomistic::build_setup(s);
  const std::string deck = atomistic::format_protocol_lmp(s, set, "RUNDIR");
  EXPECT_NE(deck.find("# scenario unit (unit.toml, fnv1a64 "), std::string::npos);
  EXPECT_NE(deck.find("# written by delam "), std::string::npos);
  EXPECT_NE(deck.find("# run:  cd RUNDIR && lmp -in in.atomistic.lmp"), std::string::npos);
  EXPECT_NE(deck.find("substrate plane is z = 0"), std::string::npos);
  const std::string sys = atomistic::format_system_lmp(s, set, "RUNDIR");
  EXPECT_NE(sys.find("run: cd RUNDIR && lmp -in in.atomistic.lmp"), std::string::npos);
  EXPECT_NE(atomistic::format_substrate_lmp(s, set, "RUNDIR")
                .find("run: cd RUNDIR && lmp -in in.atomistic.lmp"),
            std::string::npos);
  EXPECT_NE(sys.find("boundary        m m m"), std::string::npos);
  EXPECT_NE(sys.find("pair_style      airebo 3.0 1 1"), std::string::npos);
  const std::string sub = atomistic::format_substrate_lmp(s, set);
  EXPECT_NE(sub.find("region          substrate intersect 2 plane particle1"), std::string::npos);
  EXPECT_EQ(sub.find(" union "), std::string::npos);  // a union region drops the plane force
}

TEST(RunMonitor, ReadsStagesResultsAndFailures) {
  atomistic::RunMonitor m;
  for (const char* line :
       {"LAMMPS (29 Sep 2021 - Update 2)", "delam-stage 1 minimize",
        "      100   -1234.5   -1234.5",
        "delam-minimized step 20 sheet_energy_per_atom -7.4265837613 lx 25.1 ly 24.2 fnorm 1e-07",
        "delam-stage 3 contact", "delam-check contact step 300 contacted 0.5 zmin 1.0",
        "delam-contact reached step 700 contacted 0.912",
        "delam-relax met step 1200 max_displacement 0.004",
        "delam-final step 1200 contacted 0.97 away_atoms 321 e_substrate -12.5 pe -100",
        "delam-complete", "Total wall time: 0:00:01"})
    m.line(line);
  EXPECT_EQ(m.stage(), 3);
  EXPECT_FALSE(m.error().has_value());
  EXPECT_TRUE(m.finished());
  EXPECT_TRUE(m.complete());
  EXPECT_DOUBLE_EQ(m.minimized_energy_per_atom, -7.4265837613);
  EXPECT_TRUE(m.contact_reached);
  EXPECT_EQ(m.contact_step, 700);
  EXPECT_TRUE(m.relax_met);
  EXPECT_DOUBLE_EQ(m.max_displacement, 0.004);
  EXPECT_DOUBLE_EQ(m.contacted, 0.97);
  EXPECT_EQ(m.away_atoms, 321);

  atomistic::RunMonitor bad;
  bad.line("delam-stage 3 contact");
  bad.line("ERROR: Lost atoms: original 336 current 335 (src/thermo.cpp:481)");
  bad.line("ERROR: later error");
  ASSERT_TRUE(bad.error().has_value());
  EXPECT_EQ(*bad.error(), "ERROR: Lost atoms: original 336 current 335 (src/thermo.cpp:481)");
  EXPECT_FALSE(bad.finished());
}

}  // namespace
}  // namespace delam::test

namespace delam::test {
namespace {

// inputs/atomistic-reference.toml documents every [atomistic] key with its default: keep it true.
TEST(AtomisticScenario, ReferenceFileSpellsOutTheDefaults) {
  const auto doc =
      scenario::read_scenario(std::string(DELAM_SOURCE_DIR) + "/inputs/atomistic-reference.toml");
  const auto def = scenario::parse_scenario(
      "schema = 1\nname = \"d\"\n[sheet]\nsize_nm = [10.0, 10.0]\n"
      "[coarse]\nedge_band_nm = 2.0\n",
      "defaults");
  const auto &a = doc.atomistic, &b = def.atomistic;
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.bond_length, b.bond_length);
  EXPECT_EQ(a.particle_rotation_deg, b.particle_rotation_deg);
  EXPECT_EQ(a.lj.epsilon, b.lj.epsilon);
  EXPECT_EQ(a.lj.sigma, b.lj.sigma);
  EXPECT_EQ(a.lj.cutoff, b.lj.cutoff);
  const auto &p = a.protocol, &q = b.protocol;
  EXPECT_EQ(p.minimize_energy_tolerance, q.minimize_energy_tolerance);
  EXPECT_EQ(p.minimize_force_tolerance, q.minimize_force_tolerance);
  EXPECT_EQ(p.minimize_max_iterations, q.minimize_max_iterations);
  EXPECT_EQ(p.start_gap, q.start_gap);
  EXPECT_EQ(p.approach_velocity, q.approach_velocity);
  EXPECT_EQ(p.temperature, q.temperature);
  EXPECT_EQ(p.thermostat_tau, q.thermostat_tau);
  EXPECT_EQ(p.timestep, q.timestep);
  EXPECT_EQ(p.seed, q.seed);
  EXPECT_EQ(p.press_force, q.press_force);
  EXPECT_EQ(p.contact_distance, q.contact_distance);
  EXPECT_EQ(p.contact_fraction, q.contact_fraction);
  EXPECT_EQ(p.particle_clearance, q.particle_clearance);
  EXPECT_EQ(p.check_interval, q.check_interval);
  EXPECT_EQ(p.contact_max_steps, q.contact_max_steps);
  EXPECT_EQ(p.damping, q.damping);
  EXPECT_EQ(p.motion_interval, q.motion_interval);
  EXPECT_EQ(p.motion_tolerance, q.motion_tolerance);
  EXPECT_EQ(p.relax_max_steps, q.relax_max_steps);
  EXPECT_EQ(p.dump_interval, q.dump_interval);
  // the commented [atomistic.silicon] block: its values are the defaults too
  const std::string text =
      read_text(std::string(DELAM_SOURCE_DIR) + "/inputs/atomistic-reference.toml");
  for (const std::string line :
       {"# lattice = 5.431", "# thickness_nm = 3.0", "# margin_nm = 2.0", "# max_strain = 0.01"})
    EXPECT_NE(text.find(line), std::string::npos) << line;
  EXPECT_EQ(b.silicon.lattice, 5.431);
  EXPECT_EQ(b.silicon.thickness_nm, 3.0);
  EXPECT_EQ(b.silicon.margin_nm, 2.0);
  EXPECT_EQ(b.silicon.max_strain, 0.01);
}

}  // namespace
}  // namespace delam::test
