// The acceptance fields of the comparison layer as files the real LAMMPS wrote: analytic surfaces
// sampled on the coarse lattice and on a graphene honeycomb, read by LAMMPS from data files
// (atoms shuffled) and written back with write_dump in several column orders and coordinate
// styles; then loaded and measured by delam as a user's dump would be.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analytic.hpp"
#include "delam/compare/registration.hpp"
#include "delam/compare/report.hpp"
#include "delam/scenario/lattice.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

constexpr double kFwhm = 2.3548200450309493;

struct Case {
  std::string name, scenario_toml, columns, boundary = "f f f";
  compare::SheetState sheet;
  io::LammpsData data;  ///< set by the fixture
};

/// All cases are written by one LAMMPS invocation (set up once for the suite).
class AnalyticDumps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("delam-xval-analytic");
    std::vector<Case> cases;
    auto add = [&](const std::string& name, const std::string& toml, const HeightFn& f,
                   bool graphene, const std::string& columns) {
      Case c;
      c.name = name;
      c.scenario_toml = toml;
      const auto s = scenario::parse_scenario(toml, name);
      c.sheet = graphene ? graphene_sheet(s, f) : coarse_sheet(s, f);
      c.columns = columns;
      if (s.sheet.boundary == scenario::Boundary::periodic) c.boundary = "p p f";
      c.data = sheet_data(c.sheet, s);
      std::mt19937_64 rng(std::hash<std::string>{}(name));
      std::shuffle(c.data.atoms.begin(), c.data.atoms.end(),
                   rng);  // LAMMPS writes them in this order
      cases.push_back(std::move(c));
    };
    // 1. a Gaussian ridge, 20.9 nm long at 16.7 degrees, on the coarse lattice (unwrapped columns).
    add("ridge", scenario_text("ridge", 40, 40, false), gaussian_ridge(-100, -30, 100, 30, 20, 15),
        false, "id type xu yu zu");
    // 2. a star of 3 ridges from a particle, coarse lattice, another column order.
    auto star = [](int k) {
      return [k](double x, double y) {
        double v = tent(x, y, 3, -2, 20, 12);
        for (int m = 0; m < k; ++m) {
          const double a = 2 * M_PI * m / k + 0.3;
          v = std::max(
              v, gaussian_ridge(3, -2, 3 + 180 * std::cos(a), -2 + 180 * std::sin(a), 12, 9)(x, y));
        }
        return v;
      };
    };
    add("star3", scenario_text("star3", 50, 50, false, particle_table(0.3, -0.2, 4.0)), star(3),
        false, "z y x id type");
    // 3. a star of 4 on a graphene honeycomb (atomistic), scaled coordinates with image flags.
    add("star4", scenario_text("star4", 50, 50, false, particle_table(0.3, -0.2, 4.0)), star(4),
        true, "id type xs ys zs ix iy iz");
    // 4./5. offset (avoiding) and merged (joined) wrinkles from two nuclei, LAMMPS' default %g
    // format.
    const auto nuclei = nucleus_pair_field;
    const std::string nt = nucleus_table(-30, -4, -10, -4, 1.5) + nucleus_table(30, 4, 10, 4, 1.5);
    add("avoiding", scenario_text("avoiding", 80, 40, false, nt), nuclei(false), false, "id x y z");
    add("joined", scenario_text("joined", 80, 40, false, nt), nuclei(true), false, "id x y z");
    // 6. a ridge across the periodic seam, wrapped coordinates without image flags.
    {
      const std::string toml = scenario_text("seam", 40, 30, true);
      const double Lx = scenario::coarse_lattice(scenario::parse_scenario(toml, "seam")).size_x();
      add(
          "seam", toml,
          [Lx](double x, double y) {
            double v = 0;
            for (int k = -1; k <= 1; ++k)
              v = std::max(v, gaussian_ridge(Lx / 2 - 100 + k * Lx, 10, Lx / 2 + 100 + k * Lx, 10,
                                             12, 10)(x, y));
            return v;
          },
          false, "id type x y z");
    }
    // 7./8. a landscape and its shifted, rotated copy (graphene), for registration.
    auto land = [](double x, double y) {
      return 12 * std::exp(-((x - 40) * (x - 40) + (y + 25) * (y + 25)) / 800.0) +
             gaussian_ridge(-120, -60, 30, 90, 8, 10)(x, y) +
             5 * std::exp(-((x + 90) * (x + 90) + (y - 80) * (y - 80)) / 300.0);
    };
    const double th = 1.7 * M_PI / 180;
    add("land", scenario_text("land", 40, 40, false), land, true, "id type xu yu zu");
    add(
        "land_moved", scenario_text("land", 40, 40, false),
        [=](double x, double y) {
          return land(std::cos(th) * x - std::sin(th) * y + 7.3,
                      std::sin(th) * x + std::cos(th) * y - 4.6);
        },
        true, "id type xu yu zu");

    std::string deck;
    for (Case& c : cases) {
      write_text(dir_->path() / (c.name + ".toml"), c.scenario_toml);
      write_text(dir_->path() / (c.name + ".data"), io::format_lammps_data(c.data));
      deck += fmt::format(
          "clear\nunits metal\natom_style atomic\nboundary {}\nread_data {}.data\n"
          "write_dump all custom {}.dump {} modify format float {}\n",
          c.boundary, c.name, c.name, c.columns,
          c.name == "avoiding" || c.name == "joined" ? "%g" : "%.10g");
    }
    write_text(dir_->path() / "in.analytic", deck);
    const CommandOutput out = run_lammps(dir_->path(), "in.analytic", {"-log", "none"});
    ok_ = out.result.ok();
    cases_ = new std::vector<Case>(std::move(cases));
  }
  static void TearDownTestSuite() {
    delete cases_;
    delete dir_;
  }

  /// Load LAMMPS' dump of a case as a user's file and measure it like `delam measure` does.
  static compare::MeasuredRun measured(const std::string& name) {
    EXPECT_TRUE(ok_) << "LAMMPS failed to write the dumps";
    compare::MeasureOptions o;
    o.load.scenario = dir_->path() / (name + ".toml");
    return compare::measure_run(dir_->path() / (name + ".dump"), o);
  }
  static const Case& get(const std::string& name) {
    return *std::find_if(cases_->begin(), cases_->end(),
                         [&](const Case& c) { return c.name == name; });
  }

  static inline TempDir* dir_ = nullptr;
  static inline std::vector<Case>* cases_ = nullptr;
  static inline bool ok_ = false;
};

TEST_F(AnalyticDumps, GaussianRidgeGivesBackHeightWidthLengthAngle) {
  const auto r = measured("ridge");
  EXPECT_EQ(r.run.sheet.coordinates, "xu yu zu");
  EXPECT_EQ(r.run.sheet.kind, compare::SheetKind::coarse);
  EXPECT_NEAR(r.m.field.z_conformed_A, 1.0, 1e-9);
  ASSERT_EQ(r.m.wrinkles.ridges.size(), 1u);
  const compare::Ridge& q = r.m.wrinkles.ridges[0];
  EXPECT_NEAR(q.length_nm, std::hypot(200.0, 60.0) / 10, 0.5);
  EXPECT_NEAR(q.max_height_A, 20, 0.5);
  EXPECT_NEAR(q.fwhm_nm, kFwhm * 1.5, 0.5);
  EXPECT_NEAR(q.angle_deg, std::atan2(60.0, 200.0) * 180 / M_PI, 1.0);
  EXPECT_NEAR(r.m.wrinkles.max_height_A, 20, 0.5);
  // Lines of sheet atoms in the dump are known for error messages.
  EXPECT_GT(r.run.sheet.lines[0], 9);
}

TEST_F(AnalyticDumps, StarsOfThreeAndFourRidgesFromAParticle) {
  const auto a = measured("star3");
  EXPECT_EQ(a.m.wrinkles.ridges_per_particle, (std::vector<int>{3}));
  EXPECT_EQ(a.m.wrinkles.ridges.size(), 3u);
  const auto b = measured("star4");
  EXPECT_EQ(b.run.sheet.kind, compare::SheetKind::atomistic);
  EXPECT_EQ(b.run.sheet.coordinates, "xs ys zs + ix iy iz");
  EXPECT_NE(b.triangulation.find("Delaunay"), std::string::npos);
  EXPECT_EQ(b.m.wrinkles.ridges_per_particle, (std::vector<int>{4}));
  EXPECT_NEAR(b.m.field.z_conformed_A, 1.12, 1e-6);
  EXPECT_NEAR(b.m.wrinkles.center_height_A, 40, 0.2);
}

TEST_F(AnalyticDumps, OffsetWrinklesAvoidAndMergedOnesJoin) {
  const auto a = measured("avoiding");
  ASSERT_EQ(a.m.wrinkles.nuclei.size(), 2u);
  EXPECT_FALSE(a.m.wrinkles.nuclei_joined);
  const double rt = 9 * std::sqrt(2 * std::log(5.0)), dir = std::atan2(15.0, 160.0);
  for (const auto& n : a.m.wrinkles.nuclei) {
    EXPECT_NEAR(n.mu_nm, (160 + rt * std::cos(dir)) / 10, 0.5);
    EXPECT_NEAR(n.nu_nm, (15 + rt * std::sin(dir)) / 10, 0.5);
  }
  const auto b = measured("joined");
  EXPECT_TRUE(b.m.wrinkles.nuclei_joined);
}

TEST_F(AnalyticDumps, PeriodicRidgeIsContinuousAcrossTheSeam) {
  const auto r = measured("seam");
  EXPECT_TRUE(r.run.sheet.periodic);
  EXPECT_EQ(r.run.sheet.coordinates, "x y z");
  EXPECT_EQ(r.m.field.valid_cells(), r.m.field.grid.size());
  ASSERT_EQ(r.m.wrinkles.ridges.size(), 1u);
  EXPECT_NEAR(r.m.wrinkles.ridges[0].length_nm, 20, 0.5);
  // Continuity: the crest height on both sides of the seam.
  const double Lx = r.m.field.grid.period_x();
  double h1, h2;
  ASSERT_TRUE(r.m.field.at(Lx / 2 - 1, 10, h1));
  ASSERT_TRUE(r.m.field.at(-Lx / 2 + 1, 10, h2));
  EXPECT_NEAR(h1, 12, 0.3);
  EXPECT_NEAR(h2, 12, 0.3);
}

TEST_F(AnalyticDumps, AShiftedAndRotatedCopyIsRegisteredBack) {
  const auto a = measured("land");
  auto b = measured("land_moved");
  compare::RegistrationOptions ro;
  ro.max_shift_A = 20;
  ro.max_rotation_deg = 3;
  const compare::RigidTransform t = compare::register_fields(a.m.field, b.m.field, ro);
  EXPECT_NEAR(t.tx_A, 7.3, 0.5);
  EXPECT_NEAR(t.ty_A, -4.6, 0.5);
  EXPECT_NEAR(t.theta_deg, 1.7, 0.2);
  EXPECT_LT(t.rms_after_A, 0.2);
}

TEST(AtomisticModelB, SheetTypeIsSelectedAndZConformedIsTheSiliconTopPlusContact) {
  // A graphene sheet (type 1) lying 1.8 A (as in model B runs) above a Si slab's top layer (type
  // 2), with a bump; written by LAMMPS with the type column. delam's frame: the top Si layer at z =
  // 0 (a sheet 9 A above z = 0 would count as not attached).
  TempDir dir("delam-xval-model-b");
  const std::string toml = scenario_text("modelb", 20, 20, false);
  const auto s = scenario::parse_scenario(toml, "modelb");
  const compare::SheetState sheet = graphene_sheet(
      s, [](double x, double y) { return 6 * std::exp(-(x * x + y * y) / 500.0); }, 1.8);
  io::LammpsData d = sheet_data(sheet, s);
  d.atom_types = 2;
  d.masses = {12.011, 28.0855};
  std::int64_t id = static_cast<std::int64_t>(d.atoms.size()) + 1;
  for (double x = -100; x < 100; x += 3.84)
    for (double y = -100; y < 100; y += 3.84)
      for (double z : {0.0, -1.92, -3.84}) {
        io::DataAtom a;
        a.id = id++;
        a.type = 2;
        a.x = {x, y, z};
        d.atoms.push_back(a);
      }
  d.box.lo.z = -8;
  write_text(dir / "modelb.toml", toml);
  write_text(dir / "b.data", io::format_lammps_data(d));
  write_text(dir / "in.b",
             "units metal\natom_style atomic\nboundary f f f\nread_data b.data\nwrite_dump all "
             "custom b.dump id type x y z\n");
  ASSERT_TRUE(run_lammps(dir.path(), "in.b", {"-log", "none"}).result.ok());
  compare::MeasureOptions o;
  o.load.scenario = dir / "modelb.toml";
  o.load.model = "atomistic-B";
  const auto r = compare::measure_run(dir / "b.dump", o);
  EXPECT_EQ(r.run.sheet.ids.size(), sheet.ids.size());
  EXPECT_NEAR(r.m.field.z_conformed_A, 1.8, 1e-4);  // %g in the dump
  EXPECT_NEAR(r.m.wrinkles.max_height_A, 6, 0.05);
  ASSERT_FALSE(r.run.sheet.notes.empty());
  EXPECT_NE(r.run.sheet.notes[0].find("type(s) 1 of types 1,2"), std::string::npos)
      << r.run.sheet.notes[0];
  // The data file route picks carbon by its mass.
  const auto rd = compare::measure_run(dir / "b.data", o);
  EXPECT_EQ(rd.run.sheet.ids.size(), sheet.ids.size());
  EXPECT_NEAR(rd.m.field.z_conformed_A, 1.8, 1e-4);
}

}  // namespace
}  // namespace delam::test
