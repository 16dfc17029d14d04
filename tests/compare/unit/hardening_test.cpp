// Issue 9, comparison layer: bounded registration, run directories that cannot mislead
// (unknown models, unfinished runs, paths leaving the directory, labels), one particle layout
// for every model, and a sheet that is not attached said plainly.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "analytic.hpp"
#include "delam/coarse/model.hpp"
#include "delam/common/error.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/compare/registration.hpp"
#include "delam/compare/report.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string& pair_toml() {
  static const std::string t =
      scenario_text("hard", 20, 20, false, particle_table(-4, 0, 2.4) + particle_table(4, 0, 2.4));
  return t;
}

double pair_field(double x, double y) {
  return std::max({tent(x, y, -40, 0, 12, 8), tent(x, y, 40, 0, 12, 8),
                   gaussian_ridge(-40, 0, 40, 0, 8, 8)(x, y)});
}

// ---- registration: every loop bounded by what the grid can produce ------------------------

TEST(RegistrationBounds, RangesBeyondTheGridAreRefusedWithTheReason) {
  const auto s = scenario::parse_scenario(pair_toml(), "hard");
  const auto a = measure(coarse_sheet(s, pair_field), s);
  compare::RegistrationOptions o;
  o.max_shift_A = 1e7;  // --max-shift 1e6 nm: ran until killed
  std::string e = error_of([&] { compare::register_fields(a.field, a.field, o); });
  EXPECT_EQ(e.rfind("--max-shift = 1000000 nm: beyond what the grid can produce", 0), 0u) << e;
  o.max_shift_A = 50;
  o.max_rotation_deg = 1e6;
  e = error_of([&] { compare::register_fields(a.field, a.field, o); });
  EXPECT_EQ(e.rfind("--max-rotation = 1000000 degrees: rotations repeat after 180", 0), 0u) << e;
  o.max_rotation_deg = std::nan("");
  EXPECT_NE(error_of([&] { compare::register_fields(a.field, a.field, o); }), "(no error)");
}

TEST(RegistrationBounds, WideRangesAreSearchedCoarseToFineAndStillFindTheMotion) {
  const auto s = scenario::parse_scenario(pair_toml(), "hard");
  const double tx = 13.0, ty = -8.0;
  auto moved = [&](double x, double y) { return pair_field(x + tx, y + ty); };
  const auto a = measure(coarse_sheet(s, pair_field), s);
  const auto b = measure(coarse_sheet(s, moved), s);
  // Every angle (21 per level, 18 -> 0.5 degree steps) and twice the default shift range (10 A
  // -> one-cell steps): the old exhaustive search grew with both ranges.
  compare::RegistrationOptions o;
  o.max_shift_A = 100;
  o.max_rotation_deg = 180;
  const compare::RigidTransform t = compare::register_fields(a.field, b.field, o);
  EXPECT_NEAR(t.tx_A, tx, 1.0);
  EXPECT_NEAR(t.ty_A, ty, 1.0);
  EXPECT_NEAR(t.theta_deg, 0.0, 0.5);
  // The same search with the default ranges (the old exhaustive grid) ends at the same motion.
  const compare::RigidTransform d = compare::register_fields(a.field, b.field, {});
  EXPECT_NEAR(t.tx_A, d.tx_A, 0.05);
  EXPECT_NEAR(t.ty_A, d.ty_A, 0.05);
  EXPECT_NEAR(t.theta_deg, d.theta_deg, 0.01);
  EXPECT_LT(t.rms_after_A, 0.25 * t.rms_before_A);
  std::fprintf(
      stderr,
      "wide: (%.3f, %.3f) A %.4f deg rms %.3f -> %.3f; default: (%.3f, %.3f) A %.4f deg rms %.3f\n",
      t.tx_A, t.ty_A, t.theta_deg, t.rms_before_A, t.rms_after_A, d.tx_A, d.ty_A, d.theta_deg,
      d.rms_after_A);
}

// ---- run directories ----------------------------------------------------------------------

/// DIR/run: scenario.toml, final.data of the pair field, run.json of `m`.
fs::path make_run(const TempDir& dir, RunManifest& m) {
  const auto s = scenario::parse_scenario(pair_toml(), "hard");
  const compare::SheetState sh = coarse_sheet(s, pair_field, 0.995);
  const fs::path run = dir / "run";
  fs::create_directories(run);
  write_text(run / "scenario.toml", pair_toml());
  write_text(run / "final.data", io::format_lammps_data(sheet_data(sh, s)));
  if (m.outputs.empty()) m.outputs = {{"final_data", "final.data"}};
  write_run_manifest(run, m);
  return run;
}

TEST(RunDirectory, UnknownModelsAreRefusedWithTheKnownOnes) {
  TempDir dir("delam-hard");
  RunManifest m;
  m.model = "coarse-lamps";
  const fs::path run = make_run(dir, m);
  std::string e = error_of([&] { compare::load_run(run, {}); });
  EXPECT_NE(e.find("run.json: model = coarse-lamps: unknown model (known: coarse, coarse-lammps, "
                   "atomistic-A, atomistic-B, scalar)"),
            std::string::npos)
      << e;
  m.model = "coarse";
  write_run_manifest(run, m);
  compare::LoadOptions o;
  o.model = "atomistic-C";
  e = error_of([&] { compare::load_run(run, o); });
  EXPECT_EQ(e,
            "--model = atomistic-C: unknown model (known: coarse, coarse-lammps, atomistic-A, "
            "atomistic-B, scalar)");
  o.model = "coarse";
  EXPECT_EQ(compare::load_run(run, o).sheet.model, "coarse");
}

TEST(RunDirectory, ModelNamesAreTheRegistrysRunIdsAndAliases) {
  // The study name of an atomistic model ("A") is read as its run.json id (registry alias).
  for (const char* ok :
       {"coarse", "coarse-lammps", "atomistic-A", "A", "atomistic-B", "B", "scalar", ""})
    EXPECT_NO_THROW(compare::check_model_name("", "--model", ok)) << ok;
  EXPECT_EQ(error_of([] { compare::check_model_name("f.json", "model", "properties"); }),
            "f.json: model = properties: unknown model (known: coarse, coarse-lammps, "
            "atomistic-A, atomistic-B, scalar)");
}

TEST(RunDirectory, RunningOrFailedRunsAreRefusedUnlessAskedAndThenSaySo) {
  TempDir dir("delam-hard");
  RunManifest m;
  m.model = "coarse";
  m.status = "running";
  const fs::path run = make_run(dir, m);
  std::string e = error_of([&] { compare::load_run(run, {}); });
  EXPECT_NE(e.find("run.json: status = running: the run has not finished"), std::string::npos) << e;
  EXPECT_NE(e.find("--allow-incomplete"), std::string::npos) << e;
  compare::MeasureOptions o;
  o.load.allow_incomplete = true;
  const compare::MeasuredRun r = compare::measure_run(run, o);
  ASSERT_FALSE(r.run.sheet.notes.empty());
  EXPECT_EQ(r.run.sheet.notes.front().rfind("INCOMPLETE RUN: run.json status \"running\"", 0), 0u)
      << r.run.sheet.notes.front();
  const auto j = nlohmann::json::parse(compare::metrics_json_text(r));
  EXPECT_NE(j["run"]["notes"][0].get<std::string>().find("INCOMPLETE RUN"), std::string::npos);
  m.status = "failed";
  write_run_manifest(run, m);
  EXPECT_NE(error_of([&] { compare::load_run(run, {}); }).find("status = failed"),
            std::string::npos);
  m.status = "generated";  // an exported deck run by hand: its outputs are what it left
  write_run_manifest(run, m);
  EXPECT_NO_THROW(compare::load_run(run, {}));
}

TEST(RunDirectory, EveryPathInRunJsonIsConfinedToTheDirectory) {
  TempDir dir("delam-hard");
  RunManifest m;
  m.model = "coarse";
  const fs::path run = make_run(dir, m);
  // A file outside the run that would be read if followed.
  write_text(dir / "outside.data", read_text(run / "final.data"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"final_dump", "../../../etc/passwd"},
      {"final_data", "../outside.data"},
      {"final_data", (dir / "outside.data").string()},
      {"final_data", "sub/../../outside.data"},
  };
  for (const auto& [key, value] : cases) {
    m.outputs = {{key, value}};
    write_run_manifest(run, m);
    const std::string e = error_of([&] { compare::load_run(run, {}); });
    EXPECT_NE(e.find("run.json: outputs." + key + " = " + value), std::string::npos) << e;
  }
  // A symlink inside the directory that resolves outside it.
  fs::create_symlink(dir / "outside.data", run / "link.data");
  m.outputs = {{"final_data", "link.data"}};
  write_run_manifest(run, m);
  std::string e = error_of([&] { compare::load_run(run, {}); });
  EXPECT_NE(e.find("outputs.final_data = link.data: resolves (through a symlink)"),
            std::string::npos)
      << e;
  // The scenario path too.
  m.outputs = {{"final_data", "final.data"}};
  m.scenario = "../../scenario.toml";
  write_run_manifest(run, m);
  e = error_of([&] { compare::load_run(run, {}); });
  EXPECT_NE(e.find("run.json: scenario = ../../scenario.toml: the path leaves the run directory"),
            std::string::npos)
      << e;
  // A symlink that stays inside is fine.
  m.scenario = "scenario.toml";
  fs::create_symlink("final.data", run / "inside.data");
  m.outputs = {{"final_data", "inside.data"}};
  write_run_manifest(run, m);
  EXPECT_NO_THROW(compare::load_run(run, {}));
}

TEST(RunDirectory, LabelsAreCheckedBeforeAnyWork) {
  TempDir dir("delam-hard");
  RunManifest m;
  m.model = "coarse";
  const fs::path run = make_run(dir, m);
  for (const std::string& bad :
       std::vector<std::string>{"../../x", "a/b", ".hidden", "", std::string(65, 'a'), "-x"}) {
    compare::LoadOptions o;
    o.label = bad.empty() ? std::string(" ") : bad;
    const std::string e = error_of([&] { compare::load_run(run, o); });
    EXPECT_EQ(e.rfind("--label = ", 0), 0u) << bad << ": " << e;
  }
  compare::LoadOptions o;
  o.label = "cg_v2.1+fast";
  EXPECT_EQ(compare::load_run(run, o).sheet.label, "cg_v2.1+fast");
}

// ---- one particle layout for every model --------------------------------------------------

TEST(ParticleLayout, TheRotationMovesTheParticlesForEveryModel) {
  const std::string toml =
      scenario_text("rot", 20, 20, false, particle_table(5, 0, 2.4) + particle_table(-5, 0, 2.4)) +
      "[atomistic]\nparticle_rotation_deg = 30\n";
  const auto s = scenario::parse_scenario(toml, "rot");
  const double th = 30 * std::numbers::pi / 180;
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_NEAR(s.particles[0].center_nm.x, 5 * std::cos(th), 1e-12);
  EXPECT_NEAR(s.particles[0].center_nm.y, 5 * std::sin(th), 1e-12);
  EXPECT_DOUBLE_EQ(s.particles[0].listed_center_nm.x, 5.0);
  EXPECT_DOUBLE_EQ(s.particles[0].listed_center_nm.y, 0.0);
  // The coarse model's indenters sit there too.
  const coarse::System sys = coarse::build_flat_sheet(s);
  ASSERT_EQ(sys.model.indenters.size(), 2u);
  EXPECT_NEAR(sys.model.indenters[0].center.x, 50 * std::cos(th), 1e-9);
  EXPECT_NEAR(sys.model.indenters[0].center.y, 50 * std::sin(th), 1e-9);
  // And the comparison's caps: a tent over the rotated particles has its caps on them.
  auto f = [&](double x, double y) {
    return std::max(tent(x, y, 50 * std::cos(th), 50 * std::sin(th), 12, 8),
                    tent(x, y, -50 * std::cos(th), -50 * std::sin(th), 12, 8));
  };
  const auto m = measure(coarse_sheet(s, f, 0.995), s);
  const compare::Grid& g = m.field.grid;
  std::size_t caps = 0, caps_on_particles = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (!m.wrinkles.caps[static_cast<std::size_t>(j * g.nx + i)]) continue;
      ++caps;
      for (const auto& p : s.particles)
        if (std::hypot(g.x(i) - 10 * p.center_nm.x, g.y(j) - 10 * p.center_nm.y) <= 12 + 5)
          ++caps_on_particles;
    }
  EXPECT_GT(caps, 10u);
  EXPECT_EQ(caps_on_particles, caps);
}

TEST(ParticleLayout, ARunsOwnRecordOfItsParticlesWins) {
  // An atomistic run directory whose setup.json puts particle 1 elsewhere than the scenario now
  // does (e.g. generated by an older delam): the comparison uses the run's record, and says so.
  TempDir dir("delam-hard");
  RunManifest m;
  m.model = "coarse";
  const fs::path run = make_run(dir, m);
  write_text(run / "setup.json", R"({"format": "delam-atomistic-setup", "version": 1,
    "spheres": [{"particle": 0, "image": false, "center_A": [-40.0, 0.0, 12.0], "radius_A": 12.0},
                {"particle": 1, "image": false, "center_A": [39.0, 3.0, 12.0], "radius_A": 12.0}]})");
  m.outputs = {{"final_data", "final.data"}, {"geometry", "setup.json"}};
  write_run_manifest(run, m);
  const compare::LoadedRun r = compare::load_run(run, {});
  EXPECT_DOUBLE_EQ(r.scenario.particles[1].center_nm.x, 3.9);
  EXPECT_DOUBLE_EQ(r.scenario.particles[1].center_nm.y, 0.3);
  bool noted = false;
  for (const std::string& n : r.sheet.notes) noted = noted || n.find("particle 1 at") == 0;
  EXPECT_TRUE(noted);
  // A record with another particle count is refused.
  write_text(run / "setup.json", R"({"spheres": [{"particle": 0, "image": false,
    "center_A": [-40.0, 0.0, 12.0], "radius_A": 12.0}]})");
  EXPECT_NE(error_of([&] { compare::load_run(run, {}); }).find("records 1 particles"),
            std::string::npos);
}

// ---- a sheet that is not attached ---------------------------------------------------------

TEST(Degenerate, ATentThatNeverTouchesTheSubstrateIsSaidPlainly) {
  TempDir dir("delam-hard");
  const auto s = scenario::parse_scenario(pair_toml(), "hard");
  // The sheet rests on the two 24 A particles: lowest point 21 A, never within the wall range.
  auto tent_field = [](double x, double y) {
    return std::max({tent(x, y, -40, 0, 12, 60), tent(x, y, 40, 0, 12, 60), 20.0 - 1.0});
  };
  compare::SheetState sh = coarse_sheet(s, tent_field, 1.0);
  fs::create_directories(dir / "run");
  write_text(dir / "run/scenario.toml", pair_toml());
  write_text(dir / "run/final.data", io::format_lammps_data(sheet_data(sh, s)));
  RunManifest m;
  m.model = "coarse";
  m.outputs = {{"final_data", "final.data"}};
  write_run_manifest(dir / "run", m);
  for (bool fixed : {false, true}) {
    compare::MeasureOptions o;
    if (fixed) o.conformed.fixed_A = 1.0;  // --z-conformed must not switch the check off
    const compare::MeasuredRun r = compare::measure_run(dir / "run", o);
    EXPECT_FALSE(r.conformed.attached) << fixed;
    EXPECT_NEAR(r.conformed.lowest_A, 20.0, 0.01);
    const auto j = nlohmann::json::parse(compare::metrics_json_text(r));
    EXPECT_EQ(j["sheet_attached"], false);
    EXPECT_EQ(j["attachment"]["attached"], false);
    for (const char* k : {"ridges", "ridges_per_particle", "joined_particle_pairs"}) {
      EXPECT_TRUE(j[k].is_null()) << k;
      EXPECT_TRUE(j["attachment"]["not_meaningful"].contains(k)) << k;
    }
    // Heights are above the substrate plane (or the given level), not above the tent's base.
    EXPECT_NEAR(j["max_height_A"].get<double>(), 24.0 - (fixed ? 1.0 : 0.0), 1.0);
    bool noted = false;
    for (const std::string& n : r.run.sheet.notes)
      noted = noted || n.rfind("NO SHEET ATTACHED", 0) == 0;
    EXPECT_TRUE(noted);
  }
  // An attached sheet (the pair field at the wall level) is unaffected.
  TempDir dir2("delam-hard");
  RunManifest m2;
  m2.model = "coarse";
  const fs::path run2 = make_run(dir2, m2);
  const compare::MeasuredRun ok = compare::measure_run(run2, {});
  EXPECT_TRUE(ok.conformed.attached);
  const auto j = nlohmann::json::parse(compare::metrics_json_text(ok));
  EXPECT_EQ(j["sheet_attached"], true);
  EXPECT_TRUE(j["attachment"]["not_meaningful"].empty());
  EXPECT_EQ(j["joined_particle_pairs"], nlohmann::json::parse("[[0, 1]]"));
}

}  // namespace
}  // namespace delam::test
