// Scenario format v1: defaults, the lattice it defines, and every error case naming file, line,
// key and value.
#include "delam/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "delam/common/error.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::scenario {
namespace {

const char* kBase = R"(schema = 1
name = "t"
[sheet]
size_nm = [40.0, 40.0]
layers = 1
boundary = "open"
[[particles]]
center_nm = [-7.5, 0.0]
diameter_nm = 8.0
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "case.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scenario, BuiltinHasThePaperDefaults) {
  Scenario s = parse_scenario(builtin_two_particles_toml(), "builtin");
  EXPECT_EQ(s.name, "two-particles");
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.particles[1].center_nm.x, 7.5);
  EXPECT_EQ(s.sheet.layers, 1);
  EXPECT_EQ(s.sheet.boundary, Boundary::open);
  EXPECT_DOUBLE_EQ(s.coarse.lattice, 5.0);
  EXPECT_DOUBLE_EQ(s.coarse.k_stretch, 20.0);
  EXPECT_DOUBLE_EQ(s.coarse.k_bend, 1.0);
  EXPECT_DOUBLE_EQ(s.coarse.adhesion_force, 0.001);
  EXPECT_DOUBLE_EQ(s.coarse.wall_epsilon, 1.0);
  EXPECT_DOUBLE_EQ(s.coarse.wall_cutoff, 1.0);
  EXPECT_DOUBLE_EQ(s.coarse.indent_k, 1.0);
  EXPECT_DOUBLE_EQ(s.coarse.edge_spring_k, 0.001);
  EXPECT_DOUBLE_EQ(s.coarse.edge_band_nm, 5.0);
  EXPECT_DOUBLE_EQ(s.coarse.damping, 5e-4);
  EXPECT_DOUBLE_EQ(s.coarse.timestep, 0.0005);
  EXPECT_EQ(s.coarse.bending_kernel, BendingKernel::lammps);
  EXPECT_DOUBLE_EQ(s.coarse.stress_area, 12.5);
}

TEST(Scenario, LatticeFollowsTheSizeRule) {
  Scenario s = parse_scenario(kBase, "t");
  SheetLattice lat = coarse_lattice(s);
  EXPECT_EQ(lat.nx, 80);  // round(400 / 5)
  EXPECT_EQ(lat.ny, 92);  // round(400 / 4.330) = round(92.38)
  EXPECT_NEAR(lat.size_y(), 92 * 5 * std::sqrt(3.0) / 2, 1e-12);
  // Centred on the origin: the bounding box is symmetric and so is the mean position.
  double sx = 0, sy = 0;
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) {
      Vec3 p = lat.position(i, j, 0);
      sx += p.x;
      sy += p.y;
    }
  EXPECT_NEAR(sx / lat.count(), 0, 1e-9);
  EXPECT_NEAR(sy / lat.count(), 0, 1e-9);
  EXPECT_NEAR(lat.xmin(), -lat.xmax(), 1e-12);
  EXPECT_NEAR(lat.position(1, 1, 0).x - lat.position(1, 0, 0).x, 2.5,
              1e-12);  // odd rows shifted a/2
  EXPECT_NE(describe_lattice(s, lat).find("requested 40 x 40 nm"), std::string::npos);
}

TEST(Scenario, PeriodicSheetsHaveAnEvenNumberOfRows) {
  std::string text = kBase;
  text.replace(text.find("\"open\""), 6, "\"periodic\"");
  text.replace(text.find("[40.0, 40.0]"), 12, "[10.0, 10.0]");
  text.replace(text.find("diameter_nm = 8.0"), 17, "diameter_nm = 2.0");
  text.replace(text.find("[-7.5, 0.0]"), 11, "[-2.5, 0.0]");
  SheetLattice lat = coarse_lattice(parse_scenario(text, "t"));
  EXPECT_EQ(lat.ny % 2, 0);
  EXPECT_EQ(lat.ny, 24);  // 100 / 4.330 = 23.09 -> nearest even
}

TEST(Scenario, ParticlesBelowTheCoarseResolutionAreNoted) {
  const Scenario resolved = parse_scenario(kBase, "t");
  EXPECT_TRUE(coarse_resolution_notes(resolved, coarse_lattice(resolved)).empty());
  std::string text = kBase;
  text.replace(text.find("diameter_nm = 8.0"), 17, "diameter_nm = 0.6");  // 1.2 a: below 2 a
  const Scenario narrow = parse_scenario(text, "t");
  const auto notes = coarse_resolution_notes(narrow, coarse_lattice(narrow));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("1 of 1 particles (the smallest 0.6 nm across)"), std::string::npos)
      << notes[0];
  text.replace(text.find("diameter_nm = 0.6"), 17, "diameter_nm = 1.0");  // exactly 2 a: resolved
  const Scenario edge = parse_scenario(text, "t");
  EXPECT_TRUE(coarse_resolution_notes(edge, coarse_lattice(edge)).empty());
}

struct BadCase {
  const char* name;
  const char* replace;  // text in kBase to replace
  const char* with;
  std::vector<std::string> expect;  // fragments the message must contain
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class ScenarioErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioErrors, NameFileLineKeyAndValue) {
  const BadCase& c = GetParam();
  std::string text = kBase;
  if (*c.replace) {
    auto at = text.find(c.replace);
    ASSERT_NE(at, std::string::npos) << c.replace;
    text.replace(at, std::string(c.replace).size(), c.with);
  } else {
    text += c.with;
  }
  const std::string msg = error_of(text);
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  for (const auto& fragment : c.expect)
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg << "\n  lacks: " << fragment;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioErrors,
    ::testing::Values(
        BadCase{
            "unknown_top_key", "", "colour = 3\n", {"case.toml:10", "colour", "3", "unknown key"}},
        BadCase{"unknown_sheet_key",
                "layers = 1",
                "layer = 1",
                {"case.toml:5", "sheet.layer", "unknown key"}},
        BadCase{"wrong_type",
                "size_nm = [40.0, 40.0]",
                "size_nm = \"big\"",
                {"case.toml:4", "sheet.size_nm", "\"big\"", "expected an array of 2 numbers"}},
        BadCase{
            "missing_name", "name = \"t\"\n", "", {"case.toml", "name", "required key is missing"}},
        BadCase{"negative_size",
                "[40.0, 40.0]",
                "[-40.0, 40.0]",
                {"case.toml:4", "sheet.size_nm", "-40.0", "positive"}},
        BadCase{"particle_off_sheet",
                "[-7.5, 0.0]",
                "[-18.0, 0.0]",
                {"case.toml:8", "particles[0].center_nm", "-18.0", "off the"}},
        BadCase{"overlapping",
                "",
                "[[particles]]\ncenter_nm = [-2.0, 0.0]\ndiameter_nm = 8.0\n",
                {"case.toml:11", "particles[1].center_nm", "overlaps particles[0]"}},
        BadCase{"nucleus_outside",
                "",
                "[[nuclei]]\nfrom_nm = [-25.0, 5.0]\nto_nm = [-5.0, 5.0]\nwidth_nm = 1.0\n",
                {"case.toml:11", "nuclei[0].from_nm", "-25.0", "outside"}},
        BadCase{"schema",
                "schema = 1",
                "schema = 2",
                {"case.toml:1", "schema", "2", "unsupported scenario schema"}},
        BadCase{"boundary",
                "\"open\"",
                "\"closed\"",
                {"case.toml:6", "sheet.boundary", "\"closed\"", "\"open\" | \"periodic\""}},
        BadCase{"layers_zero", "layers = 1", "layers = 0", {"case.toml:5", "sheet.layers", "0"}},
        BadCase{"float_layers",
                "layers = 1",
                "layers = 1.5",
                {"case.toml:5", "sheet.layers", "1.5", "integer"}},
        BadCase{"syntax", "layers = 1", "layers = = 1", {"case.toml:5", "TOML syntax error"}},
        BadCase{"coarse_unknown",
                "",
                "[coarse]\nk_strech = 20.0\n",
                {"case.toml:11", "coarse.k_strech", "unknown key"}},
        BadCase{"coarse_negative",
                "",
                "[coarse]\nmass = -1.0\n",
                {"case.toml:11", "coarse.mass", "-1.0", "positive"}},
        BadCase{"kernel",
                "",
                "[coarse]\nbending_kernel = \"fast\"\n",
                {"case.toml:11", "coarse.bending_kernel", "\"fast\""}},
        BadCase{"adhesion_kind",
                "",
                "[coarse]\nadhesion = \"morse\"\n",
                {"case.toml:11", "coarse.adhesion", "\"morse\"", "\"constant\" | \"lj\""}},
        BadCase{"adhesion_lj_key_with_constant",
                "",
                "[coarse]\nadhesion_lj_sigma = 2.0\n",
                {"case.toml:11", "coarse.adhesion_lj_sigma", "2.0", "adhesion = \"lj\" only"}},
        BadCase{"adhesion_force_with_lj",
                "",
                "[coarse]\nadhesion = \"lj\"\nadhesion_force = 0.002\n",
                {"case.toml:12", "coarse.adhesion_force", "0.002", "\"constant\" only"}},
        BadCase{"adhesion_lj_negative",
                "",
                "[coarse]\nadhesion = \"lj\"\nadhesion_lj_epsilon = -0.5\n",
                {"case.toml:12", "coarse.adhesion_lj_epsilon", "-0.5", "positive"}},
        BadCase{"adhesion_lj_cutoff_inside_minimum",
                "",
                "[coarse]\nadhesion = \"lj\"\nadhesion_lj_sigma = 3.0\nadhesion_lj_cutoff = 3.0\n",
                {"case.toml:13", "coarse.adhesion_lj_cutoff", "3.0", "2^(1/6)"}},
        BadCase{"adhesion_lj_unknown_key",
                "",
                "[coarse]\nadhesion = \"lj\"\nadhesion_lj_eps = 0.3\n",
                {"case.toml:12", "coarse.adhesion_lj_eps", "unknown key"}},
        BadCase{"tiny_sheet",
                "[40.0, 40.0]",
                "[1.0, 1.0]",
                {"case.toml:4", "sheet.size_nm", "too small"}}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(Scenario, LjAdhesionDefaultsToModelAsWallPerCgParticle) {
  // Omitted keys: model A's wall (eps 0.04 eV, sigma 1 A, cutoff 25 A) with eps x N_C, N_C =
  // n rho (sqrt 3 / 2) a^2, rho = 4 / (3 sqrt 3 d^2) (0.3946 /A^2 at d = 1.39675 A).
  const Scenario constant = parse_scenario(std::string(kBase), "t");
  EXPECT_EQ(constant.coarse.adhesion, AdhesionKind::constant);
  EXPECT_EQ(constant.coarse.adhesion_lj_epsilon, 0.0);

  std::string text = std::string(kBase) + "[coarse]\nadhesion = \"lj\"\n";
  const Scenario s = parse_scenario(text, "t");
  ASSERT_EQ(s.coarse.adhesion, AdhesionKind::lj);
  const double d = 1.39675, rho = 4 / (3 * std::sqrt(3.0) * d * d);
  EXPECT_NEAR(rho, 0.3946, 1e-4);
  const double carbons = rho * std::sqrt(3.0) / 2 * 25.0;
  EXPECT_NEAR(lj_carbons_per_particle(s), carbons, 1e-12);
  EXPECT_NEAR(s.coarse.adhesion_lj_epsilon, 0.04 * carbons, 1e-12);
  EXPECT_EQ(s.coarse.adhesion_lj_sigma, 1.0);
  EXPECT_EQ(s.coarse.adhesion_lj_cutoff, 25.0);
  EXPECT_EQ(s.coarse.adhesion_force, 0.0);  // the constant force is switched off

  // Layers and [atomistic.lj] enter the defaults; given keys win.
  std::string two = text;
  two.replace(two.find("layers = 1"), 10, "layers = 2");
  two += "adhesion_lj_sigma = 2.5\n[atomistic.lj]\nepsilon = 0.01\ncutoff = 12.0\n";
  const Scenario t = parse_scenario(two, "t");
  EXPECT_NEAR(t.coarse.adhesion_lj_epsilon, 0.01 * 2 * carbons, 1e-12);
  EXPECT_EQ(t.coarse.adhesion_lj_sigma, 2.5);
  EXPECT_EQ(t.coarse.adhesion_lj_cutoff, 12.0);
}

TEST(Scenario, ParticleFieldIsDeterministicAndRespectsSeparation) {
  const std::string text =
      std::string(kBase) +
      "[particle_field]\ndensity_per_um2 = 2000.0\ndiameter_nm = 4.0\nseed = 7\n"
      "min_separation_nm = 6.0\n";
  Scenario a = parse_scenario(text, "t"), b = parse_scenario(text, "t");
  const auto lat = coarse_lattice(a);
  const auto expected = std::llround(2000.0 * lat.size_x() * lat.size_y() * 1e-8);
  ASSERT_EQ(static_cast<long long>(a.particles.size()), 1 + expected);
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    EXPECT_EQ(a.particles[i].center_nm.x, b.particles[i].center_nm.x);
    for (std::size_t j = 1; j < i; ++j) {
      double d = std::hypot(a.particles[i].center_nm.x - a.particles[j].center_nm.x,
                            a.particles[i].center_nm.y - a.particles[j].center_nm.y);
      EXPECT_GE(d, 6.0 - 1e-12);
    }
  }
  EXPECT_NE(
      error_of(std::string(kBase) + "[particle_field]\ndensity_per_um2 = 1e6\ndiameter_nm = 4.0\n")
          .find("densest packing"),
      std::string::npos);
}

// Issue 9 section 2: a field denser than what can fit is refused up front (it used to run until
// killed: attempts grew with the request, each checked against every placed particle).
TEST(Scenario, OverDenseParticleFieldIsRefusedUpFrontWithThePackingLimit) {
  const std::string msg = error_of(
      "schema = 1\nname = \"t\"\n[sheet]\nsize_nm = [6.0, 6.0]\nboundary = \"periodic\"\n"
      "[particle_field]\ndensity_per_um2 = 1e11\ndiameter_nm = 1.0\n");
  EXPECT_NE(msg.find("case.toml:7: particle_field.density_per_um2 = 100000000000.0: asks for"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("densest packing"), std::string::npos) << msg;
}

// A request below the packing limit but beyond what random placement reaches (it jams near 55 %)
// ends after a bounded number of attempts with the count it reached.
TEST(Scenario, JammedParticleFieldStopsAfterBoundedAttempts) {
  const std::string msg = error_of(
      std::string(kBase) + "[particle_field]\ndensity_per_um2 = 56476\ndiameter_nm = 4.0\n");
  EXPECT_NE(msg.find("could place only"), std::string::npos) << msg;
  EXPECT_NE(msg.find("of 90 particles"), std::string::npos) << msg;
}

// Issue 9 section 3: counts are formed in floating point and checked against the documented limit
// before any integer or allocation (the count printed by `scenario check` used to be negative).
TEST(Scenario, SheetBeyondTheCoarseParticleLimitIsRefusedWithCountAndBytes) {
  const std::string msg = error_of("schema = 1\nname = \"t\"\n[sheet]\nsize_nm = [1e7, 1e7]\n");
  EXPECT_NE(msg.find("case.toml:4: sheet.size_nm = [ 10000000.0, 10000000.0 ]: the coarse lattice "
                     "(a = 5 A) would have 4.62e+14 particles"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("more than the limit of 50000000 particles"), std::string::npos) << msg;
  EXPECT_NE(msg.find("PiB at ~"), std::string::npos) << msg;
  const std::string strip = error_of("schema = 1\nname = \"t\"\n[sheet]\nsize_nm = [1e9, 1e-3]\n");
  EXPECT_NE(
      strip.find("case.toml:4: sheet.size_nm = [ 1000000000.0, 0.001 ]: the coarse lattice (a "
                 "= 5 A) would have 2e+09 particles along one side"),
      std::string::npos)
      << strip;
  const std::string lattice = error_of(std::string(kBase) + "[coarse]\nlattice = 1e-6\n");
  EXPECT_NE(lattice.find("case.toml:11: coarse.lattice = 1e-06: the coarse lattice"),
            std::string::npos)
      << lattice;
}

// Issue 9 section 5: magnitudes are checked against the sheet: a 1e300 nm sphere on a periodic
// sheet used to be accepted (and "adhere" with 1.68e300 eV).
TEST(Scenario, ParticleLargerThanTheSheetIsRefusedWithKeyLineAndValue) {
  const std::string periodic =
      "schema = 1\nname = \"t\"\n[sheet]\nsize_nm = [40.0, 40.0]\nboundary = \"periodic\"\n";
  std::string msg =
      error_of(periodic + "[[particles]]\ncenter_nm = [0.0, 0.0]\ndiameter_nm = 1e300\n");
  EXPECT_NE(msg.find("case.toml:8: particles[0].diameter_nm = 1e+300: a particle 1e+300 nm across "
                     "does not fit on the 40.00 x 39.84 nm sheet"),
            std::string::npos)
      << msg;
  msg = error_of(periodic + "[particle_field]\ndensity_per_um2 = 1.0\ndiameter_nm = 50.0\n");
  EXPECT_NE(msg.find("case.toml:8: particle_field.diameter_nm = 50.0: a particle 50 nm across"),
            std::string::npos)
      << msg;
}

// Issue 9 section 6: the edge band error cites the edge_band_nm line, not the [sheet] header.
TEST(Scenario, EdgeBandErrorCitesTheKeysLine) {
  const std::string msg = error_of(
      "schema = 1\nname = \"t\"\n[sheet]\nsize_nm = [4.0, 4.0]\n[coarse]\nlattice = 5.0\n\n"
      "edge_band_nm = 3.0\n");
  EXPECT_NE(msg.find("case.toml:8: coarse.edge_band_nm = 3.0: the edge band leaves no interior"),
            std::string::npos)
      << msg;
  const std::string by_default =
      error_of("schema = 1\nname = \"t\"\n[sheet]\n\nsize_nm = [4.0, 4.0]\n");
  EXPECT_NE(by_default.find("case.toml:5: sheet.size_nm = [ 4.0, 4.0 ]: with the default "
                            "coarse.edge_band_nm = 5 nm the edge band leaves no interior"),
            std::string::npos)
      << by_default;
}

}  // namespace
}  // namespace delam::scenario
