// Loading runs: delam H5MD files carry their scenario; data files and dumps of the same sheet
// measure the same; the checks against the scenario name the offending line.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"
#include "delam/common/error.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/compare/report.hpp"
#include "delam/io/h5md.hpp"
#include "delam/io/lammps_dump.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

const std::string& toml() {
  static const std::string t =
      scenario_text("load", 20, 20, false, particle_table(-4, 0, 2.4) + particle_table(4, 0, 2.4));
  return t;
}
double field(double x, double y) {
  return std::max({tent(x, y, -40, 0, 12, 8), tent(x, y, 40, 0, 12, 8),
                   gaussian_ridge(-40, 0, 40, 0, 8, 8)(x, y)});
}

TEST(LoadRun, H5mdCarriesItsScenarioAndStressAndMeasuresLikeTheSheet) {
  TempDir dir("delam-load");
  const auto s = scenario::parse_scenario(toml(), "load");
  compare::SheetState sh = coarse_sheet(s, field, 0.995);
  for (std::size_t k = 0; k < sh.x.size(); ++k) sh.stress.push_back({1e5, 2e5, 3e3, 0, 0, 0});
  {
    io::H5mdHeader h;
    h.creator_version = "test";
    h.ids = sh.ids;
    h.scenario_toml = toml();
    io::H5mdWriter w(dir / "run.h5md", h);
    std::vector<Vec3> flat = sh.x;
    for (Vec3& p : flat) p.z = 26;
    w.append_position(0, 0, flat.data());
    w.append_position(12000, 6, sh.x.data());
    w.write_stress(12000, 6, sh.stress.data());
    w.close();
  }
  compare::MeasureOptions o;
  const compare::MeasuredRun r = compare::measure_run(dir / "run.h5md", o);
  EXPECT_EQ(r.run.scenario.name, "load");
  EXPECT_EQ(r.run.sheet.model, "coarse");
  EXPECT_EQ(r.run.sheet.step, 12000);
  EXPECT_NEAR(r.m.field.z_conformed_A, 0.995, 1e-9);
  ASSERT_TRUE(r.m.field.has_stress);
  EXPECT_NEAR(r.m.stress.trace_max_GPa, 3.03e5 * 1e-4 / 37.5, 1e-9);
  EXPECT_EQ(r.m.wrinkles.joined_pairs, (std::vector<std::array<int, 2>>{{0, 1}}));
  const auto mem = measure(sh, s);
  EXPECT_NEAR(r.m.wrinkles.delaminated_fraction, mem.wrinkles.delaminated_fraction, 1e-12);
  // Frame 0 is the flat start: no contact, and the report says so.
  o.load.frame = 0;
  const compare::MeasuredRun f0 = compare::measure_run(dir / "run.h5md", o);
  EXPECT_EQ(f0.run.sheet.step, 0);
  EXPECT_TRUE(f0.m.field.has_stress == false);
  ASSERT_FALSE(f0.run.sheet.notes.empty());
  EXPECT_NE(f0.run.sheet.notes.back().find("NO SHEET ATTACHED"), std::string::npos)
      << f0.run.sheet.notes.back();
}

TEST(LoadRun, RunDirectoryWithADataFileAndTheChecksAgainstTheScenario) {
  TempDir dir("delam-load");
  const auto s = scenario::parse_scenario(toml(), "load");
  const compare::SheetState sh = coarse_sheet(s, field, 0.995);
  fs::create_directories(dir / "run");
  write_text(dir / "run/scenario.toml", toml());
  write_text(dir / "run/final.data", io::format_lammps_data(sheet_data(sh, s)));
  RunManifest m;
  m.model = "coarse";
  m.outputs = {{"final_data", "final.data"}};
  write_run_manifest(dir / "run", m);
  const compare::MeasuredRun r = compare::measure_run(dir / "run", compare::MeasureOptions{});
  EXPECT_EQ(r.run.sheet.label, "run");
  EXPECT_EQ(r.run.sheet.ids.size(), sh.ids.size());
  EXPECT_FALSE(r.m.field.has_stress);
  EXPECT_NEAR(r.m.field.z_conformed_A, 0.995, 1e-9);

  // A coarse particle far from its lattice site: the error names its line in the data file.
  io::LammpsData d = sheet_data(sh, s);
  d.atoms[57].x.x += 60;
  write_text(dir / "run/final.data", io::format_lammps_data(d));
  try {
    compare::measure_run(dir / "run", compare::MeasureOptions{});
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("final.data:73:"), std::string::npos)
        << msg;  // 15 header lines, then atom 57
    EXPECT_NE(msg.find("particle 58 at"), std::string::npos) << msg;
    EXPECT_NE(msg.find("lattice site"), std::string::npos) << msg;
  }
  // Ids that are not the lattice order.
  d = sheet_data(sh, s);
  d.atoms[3].id = 100000;
  write_text(dir / "run/final.data", io::format_lammps_data(d));
  try {
    compare::measure_run(dir / "run", compare::MeasureOptions{});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ids must be 1.."), std::string::npos) << e.what();
  }
  // A failed run is refused.
  m.status = "failed";
  m.message = "lmp was killed";
  write_run_manifest(dir / "run", m);
  try {
    compare::measure_run(dir / "run", compare::MeasureOptions{});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lmp was killed"), std::string::npos) << e.what();
  }
}

TEST(LoadRun, AtomisticCountMustFitTheScenario) {
  TempDir dir("delam-load");
  const auto s = scenario::parse_scenario(toml(), "load");
  compare::SheetState sh = graphene_sheet(s, field);
  // Half the sheet missing.
  sh.x.resize(sh.x.size() / 2);
  sh.ids.resize(sh.x.size());
  io::DumpFrame f;
  f.box.flags = {"mm", "mm", "mm"};
  f.box.lo = {-200, -200, 0};
  f.box.hi = {200, 200, 60};
  f.columns = {"type", "x", "y", "z"};
  for (std::size_t k = 0; k < sh.x.size(); ++k) {
    f.ids.push_back(sh.ids[k]);
    for (double v : {1.0, sh.x[k].x, sh.x[k].y, sh.x[k].z}) f.values.push_back(v);
  }
  std::string text;
  io::append_dump_frame(text, f);
  write_text(dir / "half.dump", text);
  write_text(dir / "load.toml", toml());
  compare::MeasureOptions o;
  o.load.scenario = dir / "load.toml";
  o.load.model = "atomistic-A";
  try {
    compare::measure_run(dir / "half.dump", o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("half.dump:4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("holds about"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace delam::test
