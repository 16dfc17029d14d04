// Atomistic setups against the real LAMMPS executable: the relaxed graphene of the generated
// deck, the model A wall energy and forces, and the model B Tersoff bookkeeping.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "delam/atomistic/commands.hpp"
#include "delam/atomistic/deck.hpp"
#include "delam/atomistic/run_monitor.hpp"
#include "delam/atomistic/setup.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

// This machine's CI runs as root, where Open MPI refuses to start without these.
const bool kMpiAsRoot = [] {
  if (::geteuid() == 0) {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  }
  return true;
}();
using atomistic::RunFiles;

constexpr double kAireboBond = 1.39675;     // A, relaxed periodic graphene, this LAMMPS
constexpr double kAireboEnergy = -7.42658;  // eV/atom

scenario::Scenario make_scenario(const std::string& text, const std::string& name) {
  return scenario::parse_scenario(text, name + ".toml");
}

/// Generate the scenario's setup into dir/run (library call, as `delam atomistic generate`).
fs::path generate(const scenario::Scenario& s, const TempDir& dir) {
  std::ostringstream report;
  atomistic::generate(s, dir / "run", {}, report);
  return dir / "run";
}

/// Feed LAMMPS output to the run monitor, as `delam atomistic run` does.
atomistic::RunMonitor monitor_of(const std::string& output) {
  atomistic::RunMonitor m;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) m.line(line);
  return m;
}

/// Mean nearest-neighbour distance of a periodic sheet in a data file (minimum image in x, y).
double mean_bond(const io::LammpsData& d) {
  const double lx = d.box.hi.x - d.box.lo.x, ly = d.box.hi.y - d.box.lo.y;
  double sum = 0;
  for (const auto& a : d.atoms) {
    double best = 1e9;
    for (const auto& b : d.atoms) {
      if (a.id == b.id) continue;
      double dx = a.x.x - b.x.x, dy = a.x.y - b.x.y;
      dx -= lx * std::round(dx / lx);
      dy -= ly * std::round(dy / ly);
      best = std::min(best, std::hypot(dx, dy, a.x.z - b.x.z));
    }
    sum += best;
  }
  return sum / static_cast<double>(d.atoms.size());
}

constexpr const char kPeriodicSheet[] = R"(schema = 1
name = "xval-graphene"
[sheet]
size_nm = [3.0, 3.0]
boundary = "periodic"
[coarse]
edge_band_nm = 1.0
[atomistic]
bond_length = {}
)";

// Stage (i) of the generated deck on a periodic sheet built with a wrong bond length (1.42 A):
// the minimisation with the relaxed box must find AIREBO's d and E (issue: to 1e-3).
TEST(AtomisticXval, PeriodicGrapheneRelaxedByTheDeckReproducesDandE) {
  TempDir dir("delam-xval-graphene");
  const auto s = make_scenario(fmt::format(kPeriodicSheet, 1.42), "xval-graphene");
  const fs::path run = generate(s, dir);
  const auto set = atomistic::build_setup(s);
  const auto out = run_lammps(run, RunFiles::input, {"-var", "last_stage", "1"});
  const auto m = monitor_of(out.output);
  ASSERT_TRUE(m.complete()) << out.output.substr(out.output.size() > 2000 ? out.output.size() - 2000
                                                                          : 0);
  const double d_from_lx = m.minimized_lx / (3.0 * set.lattice.nx);
  const double d_from_ly = m.minimized_ly / (std::sqrt(3.0) * set.lattice.ny);
  fmt::print("relaxed from d = 1.42: E = {:.8f} eV/atom, d(lx) = {:.8f} A, d(ly) = {:.8f} A\n",
             m.minimized_energy_per_atom, d_from_lx, d_from_ly);
  EXPECT_NEAR(m.minimized_energy_per_atom / kAireboEnergy, 1.0, 1e-3);
  EXPECT_NEAR(d_from_lx / kAireboBond, 1.0, 1e-3);
  EXPECT_NEAR(d_from_ly / kAireboBond, 1.0, 1e-3);
  const auto final_data = io::read_lammps_data(run / RunFiles::final_data);
  ASSERT_EQ(static_cast<std::int64_t>(final_data.atoms.size()), set.sheet_atoms);
  const double nn = mean_bond(final_data);
  fmt::print("mean nearest-neighbour distance in final.data: {:.8f} A\n", nn);
  EXPECT_NEAR(nn / kAireboBond, 1.0, 1e-3);
}

// The default lattice is already the minimum, and the deck gives the same numbers on 2 ranks.
TEST(AtomisticXval, DefaultLatticeIsTheMinimumOnOneAndTwoRanks) {
  TempDir dir("delam-xval-graphene2");
  const auto s = make_scenario(fmt::format(kPeriodicSheet, kAireboBond), "xval-graphene2");
  const fs::path run = generate(s, dir);
  const auto one = monitor_of(run_lammps(run, RunFiles::input, {"-var", "last_stage", "1"}).output);
  const std::string mpirun = find_executable("mpirun").value_or("mpirun").string();
  const auto two_out = run_command({mpirun, "-np", "2", lammps_executable(), "-in", RunFiles::input,
                                    "-var", "last_stage", "1", "-log", "log.np2"},
                                   run);
  ASSERT_TRUE(two_out.result.ok()) << two_out.output;
  const auto two = monitor_of(two_out.output);
  ASSERT_TRUE(one.complete() && two.complete());
  EXPECT_NEAR(one.minimized_energy_per_atom / kAireboEnergy, 1.0, 1e-5);
  EXPECT_NEAR(one.minimized_lx, atomistic::build_setup(s).lattice.size_x(), 1e-4);
  EXPECT_NEAR(two.minimized_energy_per_atom, one.minimized_energy_per_atom, 1e-9);
  EXPECT_NEAR(two.minimized_lx, one.minimized_lx, 1e-9);
}

// ---- model A: the wall ----

struct Probe {
  double e = 0, fx = 0, fy = 0, fz = 0;
};

/// C atoms at `points` (pair style switched off, so they may overlap) under the generated
/// system.lmp + substrate.lmp: each atom's wall energy as the deck reports it and LAMMPS' force.
std::vector<Probe> probe(const fs::path& run, const std::vector<Vec3>& points,
                         const atomistic::AtomisticSetup& set) {
  std::string atoms;
  for (std::size_t i = 0; i < points.size(); ++i)
    atoms +=
        fmt::format("{} 1 {:.17g} {:.17g} {:.17g}\n", i + 1, points[i].x, points[i].y, points[i].z);
  write_text(
      run / "probe.data",
      fmt::format(
          "probe\n\n{} atoms\n1 atom types\n\n{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\n"
          "Masses\n\n1 12.011\n\nAtoms # atomic\n\n{}",
          points.size(), set.box_lo.x, set.box_hi.x, set.box_lo.y, set.box_hi.y, -1.0, 200.0,
          atoms));
  std::string input =
      "variable data index probe.data\ninclude system.lmp\n"
      "pair_style zero 12.0\npair_coeff * *\n"  // only the wall acts
      "include substrate.lmp\nthermo_style custom step pe v_e_substrate\nrun 0\n";
  for (std::size_t i = 1; i <= points.size(); ++i)
    input += fmt::format(
        "print \"PROBE{0} $(v_e_wall_atom[{0}]:%.17g) $(fx[{0}]:%.17g) $(fy[{0}]:%.17g) "
        "$(fz[{0}]:%.17g)\"\n",
        i);
  write_text(run / "probe.lmp", input);
  const auto out = run_lammps(run, "probe.lmp", {"-log", "none"});
  std::vector<Probe> result;
  for (std::size_t i = 1; i <= points.size(); ++i) {
    const auto v = tagged_values(out.output, fmt::format("PROBE{}", i));
    result.push_back(v.size() == 4 ? Probe{v[0], v[1], v[2], v[3]} : Probe{});
  }
  return result;
}

Probe probe(const fs::path& run, const Vec3& p, const atomistic::AtomisticSetup& set) {
  return probe(run, std::vector<Vec3>{p}, set)[0];
}

double lj(double r, double eps, double sig, double rc) {
  auto e = [&](double x) { return 4 * eps * (std::pow(sig / x, 12) - std::pow(sig / x, 6)); };
  return r < rc ? e(r) - e(rc) : 0.0;
}

constexpr const char kWallScenario[] = R"(schema = 1
name = "xval-wall"
[sheet]
size_nm = [{0}, {0}]
boundary = "{1}"
[[particles]]
center_nm = [{2}, 0.0]
diameter_nm = {3}
[coarse]
edge_band_nm = 1.0
[atomistic]
model = "A"
particle_rotation_deg = 0.0
[atomistic.protocol]
particle_clearance = 1.2
)";

TEST(AtomisticXval, ModelAWallEnergyIsMinusEpsAtTheMinimumOfPlaneAndSphere) {
  TempDir dir("delam-xval-wall");
  const auto s = make_scenario(fmt::format(kWallScenario, 12.0, "open", 0.0, 8.0), "xval-wall");
  const fs::path run = generate(s, dir);
  const auto set = atomistic::build_setup(s);
  const double eps = 0.04, sig = 1.0, rc = 25.0, rmin = std::pow(2.0, 1.0 / 6.0) * sig;
  // plane only: 2^(1/6) sigma above z = 0, 78 A from the 40 A sphere's axis (beyond R + rc)
  const Probe plane = probe(run, {-55.0, -55.0, rmin}, set);
  fmt::print("plane minimum: E = {:.12g} eV, F = ({:.3g}, {:.3g}, {:.3g}) eV/A\n", plane.e,
             plane.fx, plane.fy, plane.fz);
  EXPECT_NEAR(plane.e, -eps, 1e-9);
  EXPECT_NEAR(plane.e, lj(rmin, eps, sig, rc), 1e-15);
  EXPECT_NEAR(plane.fz, 0.0, 1e-12);
  // sphere only: 2^(1/6) sigma above its top (81 A above the plane, beyond rc)
  const Probe top = probe(run, {0.0, 0.0, 80.0 + rmin}, set);
  fmt::print("sphere minimum: E = {:.12g} eV, F = ({:.3g}, {:.3g}, {:.3g}) eV/A\n", top.e, top.fx,
             top.fy, top.fz);
  EXPECT_NEAR(top.e, -eps, 1e-9);
  EXPECT_NEAR(top.fz, 0.0, 1e-12);
}

/// LAMMPS' wall force against central differences of the deck's reported energy.
void expect_force_is_minus_gradient(const fs::path& run, const atomistic::AtomisticSetup& set,
                                    const Vec3& p, double min_force) {
  const double h = 1e-5;
  const auto v = probe(run,
                       {p, p + Vec3{h, 0, 0}, p - Vec3{h, 0, 0}, p + Vec3{0, h, 0},
                        p - Vec3{0, h, 0}, p + Vec3{0, 0, h}, p - Vec3{0, 0, h}},
                       set);
  const double g[3] = {(v[1].e - v[2].e) / (2 * h), (v[3].e - v[4].e) / (2 * h),
                       (v[5].e - v[6].e) / (2 * h)};
  const double f[3] = {v[0].fx, v[0].fy, v[0].fz};
  fmt::print(
      "at ({}, {}, {}): E = {:.10g}, F = ({:.10g}, {:.10g}, {:.10g}), -grad E = ({:.10g}, {:.10g}, "
      "{:.10g})\n",
      p.x, p.y, p.z, v[0].e, f[0], f[1], f[2], -g[0], -g[1], -g[2]);
  EXPECT_GT(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), min_force);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(f[k], -g[k], 1e-7 + 1e-6 * std::abs(f[k])) << "component " << k;
}

TEST(AtomisticXval, ModelAWallForceIsTheGradientOfTheReportedEnergy) {
  TempDir dir("delam-xval-wallfd");
  const auto s = make_scenario(fmt::format(kWallScenario, 12.0, "open", 0.0, 8.0), "xval-wallfd");
  const fs::path run = generate(s, dir);
  const auto set = atomistic::build_setup(s);
  // plane alone (a union region would lose this force), then the neck where plane and sphere both
  // act
  expect_force_is_minus_gradient(run, set, {-55.0, -55.0, 1.5}, 0.01);
  const Probe plane = probe(run, {-55.0, -55.0, 1.5}, set);
  EXPECT_NEAR(plane.fz, 24 * 0.04 / 1.5 * (2 * std::pow(1 / 1.5, 12) - std::pow(1 / 1.5, 6)),
              1e-12);
  // 3 A above the plane and 1.2 A from the sphere's surface, where both surfaces act
  const Vec3 neck{12.7, 12.7, 3.0};
  EXPECT_NEAR(std::hypot(neck.x, neck.y, neck.z - 40.0) - 40.0, 1.15, 0.05);
  expect_force_is_minus_gradient(run, set, neck, 0.01);
}

TEST(AtomisticXval, ModelAPeriodicImageOfASphereActsAcrossTheSeam) {
  TempDir dir("delam-xval-seam");
  // 6 nm periodic box, a 2 nm particle 0.3 nm from the +x face: its image reaches x < -Lx/2 + 1 nm
  const auto s = make_scenario(fmt::format(kWallScenario, 6.0, "periodic", 2.4, 2.0), "xval-seam");
  const fs::path run = generate(s, dir);
  const auto set = atomistic::build_setup(s);
  const double lx = set.lattice.size_x();
  const Vec3 c = set.spheres[0].center;
  // a point 1.5 A from the image sphere's surface, on the -x side of the box
  const Vec3 p{c.x - lx + 11.5, c.y, c.z};
  ASSERT_LT(p.x, -lx / 2 + 10);
  const Probe at = probe(run, p, set);
  const double expected = lj(1.5, 0.04, 1.0, 25.0) + lj(c.z, 0.04, 1.0, 25.0) +
                          lj(std::hypot(lx - 11.5, 0.0) - 10.0, 0.04, 1.0, 25.0);
  fmt::print("across the seam: E = {:.12g} (expected {:.12g}), fx = {:.6g}\n", at.e, expected,
             at.fx);
  EXPECT_NEAR(at.e, expected, 1e-12);
  EXPECT_LT(at.fx, -0.01);  // 1.5 A > 2^(1/6) sigma: attracted toward the image, i.e. toward -x
  expect_force_is_minus_gradient(run, set, p, 0.01);
}

// ---- model B: Tersoff bookkeeping ----

const char* kSiliconScenario = R"(schema = 1
name = "xval-silicon"
[sheet]
size_nm = [2.2, 2.2]
boundary = "open"
[coarse]
edge_band_nm = 0.5
[atomistic]
model = "B"
[atomistic.silicon]
thickness_nm = 0.6
margin_nm = 0.3
)";

struct TersoffEnergies {
  double tersoff = 0, airebo = 0, pe = 0, fz_sheet = 0;
};

TersoffEnergies tersoff_energies(const fs::path& run, const std::string& commands) {
  write_text(run / "probe.lmp", "variable data index start.data\ninclude system.lmp\n" + commands +
                                    "variable fz_sheet equal fcm(sheet,z)\n"
                                    "thermo_style custom step pe c_e_tersoff c_e_airebo\nrun 0\n"
                                    "print \"TERSOFF $(c_e_tersoff:%.17g) $(c_e_airebo:%.17g) "
                                    "$(pe:%.17g) $(v_fz_sheet:%.17g)\"\n");
  const auto out = run_lammps(run, "probe.lmp", {"-log", "none"});
  const auto v = tagged_values(out.output, "TERSOFF");
  if (v.size() != 4) return {};
  return {v[0], v[1], v[2], v[3]};
}

TEST(AtomisticXval, ModelBTersoffIsZeroForTheSheetAndSiSiForTheSlab) {
  TempDir dir("delam-xval-silicon");
  const auto s = make_scenario(kSiliconScenario, "xval-silicon");
  const fs::path run = generate(s, dir);
  const auto set = atomistic::build_setup(s);
  ASSERT_GT(set.slab_atoms, 200);

  const auto sheet = tersoff_energies(run, "delete_atoms group substrate\n");
  fmt::print("sheet alone: tersoff {} eV, airebo {:.10g} eV, pe {:.10g} eV\n", sheet.tersoff,
             sheet.airebo, sheet.pe);
  EXPECT_EQ(sheet.tersoff, 0.0);
  EXPECT_NEAR(sheet.airebo, sheet.pe, 1e-9);
  EXPECT_LT(sheet.airebo / static_cast<double>(set.sheet_atoms),
            -6.5);  // a small open flake: edges

  const auto slab = tersoff_energies(run, "delete_atoms group sheet\n");
  // the same atoms with the stock Tersoff 1989 Si-Si, no AIREBO at all
  write_text(
      run / "stock.lmp",
      "units metal\natom_style atomic\nboundary m m m\nread_data start.data\ngroup sheet type 1\n"
      "delete_atoms group sheet\npair_style hybrid tersoff\n"
      "pair_coeff * * tersoff /usr/share/lammps/potentials/SiC.tersoff NULL Si\n"
      "pair_coeff 1 1 none\npair_coeff 1 2 none\nrun 0\n"
      "print \"STOCK $(pe:%.17g)\"\n");
  const auto stock = tagged_values(run_lammps(run, "stock.lmp", {"-log", "none"}).output, "STOCK");
  ASSERT_EQ(stock.size(), 1u);
  fmt::print("slab alone: tersoff {:.12g} eV (stock Si-Si {:.12g} eV, {} Si atoms)\n", slab.tersoff,
             stock[0], set.slab_atoms + set.particle_atoms);
  EXPECT_NEAR(slab.tersoff, stock[0], 1e-9 * std::abs(stock[0]));
  EXPECT_NEAR(slab.airebo, 0.0, 1e-12);
  EXPECT_LT(stock[0] / static_cast<double>(set.slab_atoms), -3.0);

  // the generated start: the sheet out of range, so the Tersoff energy is the slab's alone
  const auto start = tersoff_energies(run, "");
  EXPECT_NEAR(start.tersoff, slab.tersoff, 1e-9 * std::abs(slab.tersoff));
  // in contact: the lowest C atoms 2 A above the top Si layer
  const auto contact = tersoff_energies(
      run, fmt::format("displace_atoms sheet move 0 0 {} units box\n", 2.0 - set.start_height));
  const double c_si = contact.tersoff - slab.tersoff;
  fmt::print(
      "in contact at z = 2 A: C-Si Tersoff energy {:.10g} eV, net force on the sheet {:.6g} eV/A\n",
      c_si, contact.fz_sheet);
  EXPECT_GT(std::abs(c_si), 1.0);
  EXPECT_GT(std::abs(contact.fz_sheet), 1.0);
  EXPECT_NEAR(contact.airebo, sheet.airebo,
              1e-9 * std::abs(sheet.airebo));  // AIREBO never sees the Si
}

}  // namespace
}  // namespace delam::test
