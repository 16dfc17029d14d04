// The native coarse model against the real LAMMPS executable: per-atom forces, energies and
// stress/atom of `run 0` on perturbed sheets, and a 2000-step damped trajectory.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "delam/coarse/dynamics.hpp"
#include "delam/coarse/lammps_files.hpp"
#include "delam/coarse/protocol.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::test {
namespace {

struct Case {
  std::string name;
  std::string boundary;
  int layers;
  double velocity;  // A/ps noise (exercises ke stress and the viscous force in run 0)
  std::string adhesion = "constant";  // "lj": the 12-6 wall, exported as fix wall/lj126
  double coarsening = 1;  // c: the geometry is scaled by c too, so the lattice stays 24 x 28
};

std::string case_scenario(const Case& c) {
  // 12 x 12 nm sheet, two 3 nm particles (one across the seam when periodic), one nucleus; at
  // coarsening c every length is c times larger (the same 24 x 28 lattice of spacing 5c A, with
  // the c^2-scaled per-particle constants of coarse::derive_constants).
  const bool periodic = c.boundary == "periodic";
  const double k = c.coarsening;
  return fmt::format(
      R"(schema = 1
name = "xval-{0}"
[sheet]
size_nm = [{5}, {5}]
layers = {1}
boundary = "{2}"
[[particles]]
center_nm = [{6}, 0.0]
diameter_nm = {7}
[[particles]]
center_nm = [{3}, {8}]
diameter_nm = {7}
[[nuclei]]
from_nm = [{9}, {10}]
to_nm = [{8}, {11}]
width_nm = {12}
force = 0.01
[coarse]
edge_band_nm = {7}
adhesion = "{4}"
coarsening = {13}
)",
      c.name, c.layers, c.boundary, k * (periodic ? 5.6 : 2.5), c.adhesion, 12.0 * k, -2.5 * k,
      2.0 * k, -1.0 * k, -4.5 * k, 3.0 * k, 4.0 * k, 1.0 * k, k);
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class CoarseParity : public ::testing::TestWithParam<Case> {};

/// lj cases (model A's wall, sigma 1 A): the states above lie 0.1-1 A above the plane, deep in
/// the wall's repulsive core; lift the particles on the plane 0.6 A, toward its minimum (1.12 A),
/// keeping some inside the harmonic wall's range and the draped ones inside the spheres. (A 12-6
/// wall with sigma 0.4 A made these 2000 steps chaotic at the paper's 0.5 fs timestep: a 1e-12 A
/// perturbation grew to 8e-3 A.)
void lift_for_lj(const Case& c, coarse::System& sys) {
  if (c.adhesion != "lj") return;
  for (Vec3& p : sys.state.x)
    if (p.z < 1.5) p.z += 0.6;
}

/// Perturbed sheet of the case, written as a LAMMPS data file; returns the scenario.
/// `smooth`: a flat state in gentle contact (for dynamics), else a rough drape over the spheres
/// with large forces and deep contacts (for run 0).
scenario::Scenario make_perturbed(const Case& c, const std::filesystem::path& data,
                                  std::uint64_t seed, bool smooth) {
  scenario::Scenario s = scenario::parse_scenario(case_scenario(c), "xval-" + c.name);
  coarse::System sys = coarse::build_flat_sheet(s);
  if (smooth)
    flat_in_contact(sys, seed, 0.05, c.velocity);
  else
    perturb_into_contact(sys, seed, 0.3, 0.3, c.velocity);
  lift_for_lj(c, sys);
  write_text(data, io::format_lammps_data(coarse::to_lammps_data(sys, "xval perturbed sheet")));
  return s;
}

TEST_P(CoarseParity, Run0ForcesEnergiesAndStressMatchLammps) {
  const Case c = GetParam();
  TempDir dir("delam-xval-run0");
  const scenario::Scenario s = make_perturbed(c, dir / "perturbed.data", 17 + c.layers, false);
  const io::LammpsData data = io::read_lammps_data(dir / "perturbed.data");
  coarse::System sys = coarse::system_from_data(s, data, "perturbed.data");
  ASSERT_FALSE(sys.model.nuclei[0].members.empty());
  // the coarsened model really is what both sides run: a' = 5c A, mass c^2, step c x 0.5 fs
  EXPECT_DOUBLE_EQ(sys.model.bond.r0, 5.0 * c.coarsening);
  EXPECT_DOUBLE_EQ(sys.model.mass, c.coarsening * c.coarsening);
  EXPECT_DOUBLE_EQ(sys.model.timestep, 0.0005 * c.coarsening);
  if (c.boundary == "open") {
    ASSERT_FALSE(sys.model.edge.members.empty());
  }

  write_text(dir / "model.lmp", coarse::format_model_lmp(s, sys));
  // The energy of every term of the table, as the exported deck names it.
  std::string columns, printed;
  for (const coarse::TermInfo& t : coarse::kTerms) {
    columns += fmt::format(" v_{}", t.lammps_variable);
    printed += fmt::format(" $(v_{}:%.17g)", t.lammps_variable);
  }
  write_text(dir / "in.run0", fmt::format(R"LMP(variable data index perturbed.data
include model.lmp
thermo_style custom step pe{}
dump d all custom 1 run0.dump id x y z fx fy fz c_pe_atom c_stress[*]
dump_modify d sort id format float %.17g
run 0
print "DELAM_ENERGY{}"
)LMP",
                                          columns, printed));
  const CommandOutput out = run_lammps(dir.path(), "in.run0");
  ASSERT_TRUE(out.result.ok());
  const std::vector<double> lmp_e = tagged_values(out.output, "DELAM_ENERGY");
  ASSERT_EQ(lmp_e.size(), coarse::kTerms.size());

  const coarse::StateReport mine = coarse::report_state(sys);
  const coarse::Energies& e = mine.eval.energy;
  // Contact is real: every term is active.
  EXPECT_GT(e.wall, 0);
  EXPECT_GT(e.indent, 0);
  EXPECT_NE(e.nuclei, 0);
  EXPECT_NE(e.adhesion, 0);
  // The lj wall's bar is 1e-8 (issue 11); the paper's terms keep theirs.
  const bool lj = c.adhesion == "lj";
  const double energy_tol = lj ? 1e-8 : 1e-10, force_tol = lj ? 1e-8 : 1e-9;
  auto rel = [](double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); };
  for (std::size_t k = 0; k < coarse::kTerms.size(); ++k) {
    const coarse::TermInfo& t = coarse::kTerms[k];
    if (t.energy == &coarse::Energies::edge_springs && c.boundary != "open") continue;
    const double mine_k = e.*t.energy;
    EXPECT_LT(rel(mine_k, lmp_e[k]), energy_tol) << t.name << ": " << mine_k << " vs " << lmp_e[k];
  }

  const auto frames = io::read_dump((dir / "run0.dump").string());
  ASSERT_EQ(frames.size(), 1u);
  const io::DumpFrame& f = frames[0];
  ASSERT_EQ(f.ids.size(), sys.state.x.size());
  // Both sides sorted by id; our particles are in id order.
  for (std::size_t i = 0; i < f.ids.size(); ++i) ASSERT_EQ(f.ids[i], sys.ids[i]);

  const char* force_cols[] = {"fx", "fy", "fz"};
  double fmax = 0, ferr = 0;
  for (int d = 0; d < 3; ++d) {
    auto col = dump_column(f, force_cols[d]);
    for (std::size_t i = 0; i < col.size(); ++i) {
      const Vec3& fi = mine.force[i];
      const double v = d == 0 ? fi.x : d == 1 ? fi.y : fi.z;
      fmax = std::max(fmax, std::abs(col[i]));
      ferr = std::max(ferr, std::abs(v - col[i]));
    }
  }
  EXPECT_GT(fmax, 1.0);
  EXPECT_LT(ferr, force_tol * fmax) << "max force error " << ferr << " of " << fmax;

  double smax = 0, serr = 0;
  for (int k = 0; k < 6; ++k) {
    auto col = dump_column(f, fmt::format("c_stress[{}]", k + 1));
    for (std::size_t i = 0; i < col.size(); ++i) {
      smax = std::max(smax, std::abs(col[i]));
      serr = std::max(serr, std::abs(mine.stress[i][k] - col[i]));
    }
  }
  EXPECT_GT(smax, 1.0);
  EXPECT_LT(serr, force_tol * smax) << "max stress error " << serr << " of " << smax;

  auto pe = dump_column(f, "c_pe_atom");
  double pmax = 0, perr = 0;
  for (std::size_t i = 0; i < pe.size(); ++i) {
    pmax = std::max(pmax, std::abs(pe[i]));
    perr = std::max(perr, std::abs(mine.eval.pe[i] - pe[i]));
  }
  EXPECT_LT(perr, force_tol * pmax);
  std::fprintf(stderr, "[%s] max |F| %.3g eV/A err %.2e; max |S| %.3g bar*A^3 err %.2e\n",
               c.name.c_str(), fmax, ferr, smax, serr);
}

TEST_P(CoarseParity, DampedTrajectoryMatchesExportedDeck) {
  const Case c = GetParam();
  TempDir dir("delam-xval-traj");
  const scenario::Scenario s = make_perturbed(c, dir / "start.data", 101 + c.layers, true);
  coarse::System sys =
      coarse::system_from_data(s, io::read_lammps_data(dir / "start.data"), "start.data");
  coarse::write_lammps_deck(s, sys, dir.path(), dir.path().string());

  // Two criterion chunks of 1000 steps, as the deck's protocol loop runs them.
  const CommandOutput out = run_lammps(dir.path(), coarse::DeckFiles::input,
                                       {"-var", "chunk", "1000", "-var", "maxsteps", "2000"});
  ASSERT_TRUE(out.result.ok());
  coarse::ProtocolOptions opt;
  opt.snapshot_interval = 1000;
  opt.max_steps = 2000;
  opt.tolerance = 1e-12;
  opt.quiet = true;
  const coarse::ProtocolResult res = coarse::run_damped_protocol(sys, opt);
  ASSERT_EQ(res.steps, 2000);

  const auto frames = io::read_dump((dir / "final.dump").string());
  ASSERT_EQ(frames.back().timestep, 2000);
  const auto xu = dump_column(frames.back(), "xu"), yu = dump_column(frames.back(), "yu"),
             zu = dump_column(frames.back(), "zu");
  ASSERT_EQ(xu.size(), sys.state.x.size());
  double err = 0, moved = 0;
  coarse::System start =
      coarse::system_from_data(s, io::read_lammps_data(dir / "start.data"), "start.data");
  for (std::size_t i = 0; i < xu.size(); ++i) {
    const Vec3& x = sys.state.x[i];
    err = std::max({err, std::abs(x.x - xu[i]), std::abs(x.y - yu[i]), std::abs(x.z - zu[i])});
    moved = std::max(moved, norm(x - start.state.x[i]));
  }
  EXPECT_GT(moved, 0.1);  // the run did something
  EXPECT_LT(err, 1e-6) << "max coordinate difference " << err << " A after 2000 steps";
  std::fprintf(stderr, "[%s] 2000 steps: max move %.3g A, max |dx| vs LAMMPS %.2e A\n",
               c.name.c_str(), moved, err);
}

TEST_P(CoarseParity, FastLatticePathTrajectoryMatchesExportedDeck) {
  const Case c = GetParam();
  TempDir dir("delam-xval-fast");
  scenario::Scenario s = scenario::parse_scenario(case_scenario(c), "xval-" + c.name);
  coarse::System sys = coarse::build_flat_sheet(s);
  flat_in_contact(sys, 202 + c.layers, 0.05, c.velocity);
  lift_for_lj(c, sys);
  sys.model = coarse::build_model(s, scenario::coarse_lattice(s), sys.state.x);
  coarse::write_lammps_deck(s, sys, dir.path(), dir.path().string());
  const CommandOutput out = run_lammps(dir.path(), coarse::DeckFiles::input,
                                       {"-var", "chunk", "1000", "-var", "maxsteps", "2000"});
  ASSERT_TRUE(out.result.ok());
  const std::vector<Vec3> start = sys.state.x;
  coarse::ProtocolOptions opt;
  opt.snapshot_interval = 1000;
  opt.max_steps = 2000;
  opt.tolerance = 1e-12;
  opt.quiet = true;
  opt.threads = 2;
  ASSERT_TRUE(sys.lattice.has_value());
  coarse::run_damped_protocol(sys, opt);
  const auto frames = io::read_dump((dir / "final.dump").string());
  const auto xu = dump_column(frames.back(), "xu"), yu = dump_column(frames.back(), "yu"),
             zu = dump_column(frames.back(), "zu");
  ASSERT_EQ(xu.size(), sys.state.x.size());
  double err = 0, moved = 0;
  for (std::size_t i = 0; i < xu.size(); ++i) {
    const Vec3& x = sys.state.x[i];
    err = std::max({err, std::abs(x.x - xu[i]), std::abs(x.y - yu[i]), std::abs(x.z - zu[i])});
    moved = std::max(moved, norm(x - start[i]));
  }
  EXPECT_GT(moved, 0.1);
  EXPECT_LT(err, 1e-6) << "max coordinate difference " << err << " A after 2000 steps";
  std::fprintf(stderr, "[%s] fast path, 2000 steps: max move %.3g A, max |dx| vs LAMMPS %.2e A\n",
               c.name.c_str(), moved, err);
}

INSTANTIATE_TEST_SUITE_P(
    Sheets, CoarseParity,
    ::testing::Values(Case{"open_n1", "open", 1, 0.0}, Case{"periodic_n1", "periodic", 1, 0.0},
                      Case{"open_n5", "open", 5, 0.5}, Case{"periodic_n5", "periodic", 5, 0.5},
                      Case{"open_n1_lj", "open", 1, 0.0, "lj"},
                      Case{"periodic_n5_lj", "periodic", 5, 0.5, "lj"},
                      Case{"open_n1_c2", "open", 1, 0.0, "constant", 2},
                      Case{"periodic_n5_c4", "periodic", 5, 0.5, "constant", 4},
                      Case{"open_n1_lj_c4", "open", 1, 0.0, "lj", 4}),
    [](const auto& p) { return p.param.name; });

}  // namespace
}  // namespace delam::test
