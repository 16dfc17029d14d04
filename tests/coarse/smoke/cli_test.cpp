// The delam CLI end to end: coarse run / eval / export-lammps on reduced inputs, files readable
// by ase and MDAnalysis, and every bad-input path (one line, non-zero exit, nothing left behind).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delam/io/lammps_dump.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

const std::string kInputs = std::string(DELAM_SOURCE_DIR) + "/inputs";
const std::string kSmoke = kInputs + "/smoke-two-particles.toml";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

/// Expected positions (id,x,y,z) of a dump's last frame, for tests/coarse/smoke/check_readers.py.
void write_expected_csv(const fs::path& dump, const fs::path& csv) {
  const auto frames = io::read_dump(dump.string());
  const auto& f = frames.back();
  const auto x = dump_column(f, "x"), y = dump_column(f, "y"), z = dump_column(f, "z");
  std::string text;
  for (std::size_t i = 0; i < f.ids.size(); ++i)
    text += fmt::format("{},{},{},{}\n", f.ids[i], x[i], y[i], z[i]);
  write_text(csv, text);
}

void expect_python_readers(const fs::path& csv, const fs::path& data, const fs::path& dump) {
  const CommandOutput out = run_command(
      {"/usr/bin/python3", std::string(DELAM_SOURCE_DIR) + "/tests/coarse/smoke/check_readers.py",
       csv.string(), "--data", data.string(), "--dump", dump.string()});
  EXPECT_TRUE(out.result.ok()) << out.output;
  for (const char* reader : {"ok: ase lammps-data", "ok: MDAnalysis DATA",
                             "ok: ase lammps-dump-text", "ok: MDAnalysis LAMMPSDUMP"})
    EXPECT_NE(out.output.find(reader), std::string::npos) << out.output;
}

TEST(CoarseCli, RunWritesCompleteOutputsThatAseAndMdanalysisRead) {
  TempDir dir("delam-smoke-run");
  const fs::path out = dir / "run";
  const CommandOutput r =
      run_delam({"coarse", "run", kSmoke, "-o", out.string(), "--steps", "3000", "-q"});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_NE(r.output.find("results written to " + fs::absolute(out).string()), std::string::npos)
      << r.output;
  for (const char* f : {"final.data", "final.dump", "summary.json", "run.json", "scenario.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
  std::ifstream in(out / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["steps"], 3000);
  EXPECT_EQ(summary["criterion"]["met"], false);  // 3000 steps cannot settle a falling sheet
  EXPECT_EQ(summary["lattice"]["particles"], 672);
  EXPECT_GT(summary["energy_eV"]["adhesion"].get<double>(), 0);
  EXPECT_LT(summary["omega_max_dt"].get<double>(), 2.0);
  write_expected_csv(out / "final.dump", dir / "expected.csv");
  expect_python_readers(dir / "expected.csv", out / "final.data", out / "final.dump");
}

TEST(CoarseCli, RunToTheCriterionSettlesOnTheParticles) {
  TempDir dir("delam-smoke-criterion");
  const fs::path out = dir / "run";
  const CommandOutput r = run_delam({"coarse", "run", kSmoke, "-o", out.string(), "-q"});
  ASSERT_TRUE(r.result.ok()) << r.output;
  std::ifstream in(out / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["criterion"]["met"], true) << summary.dump(2);
  EXPECT_LT(summary["criterion"]["last_max_displacement_A"].get<double>(), 0.01);
  EXPECT_LT(summary["max_force_eV_per_A"].get<double>(), 1e-5);
  // Settled as a tent on the two 2 nm particles (this small sheet, held by its edge springs,
  // stays suspended above the substrate), sinking slightly into the soft indenters.
  EXPECT_GT(summary["z_range_A"][0].get<double>(), 0.0);
  EXPECT_GT(summary["z_range_A"][1].get<double>(), 18.5);
  EXPECT_LT(summary["z_range_A"][1].get<double>(), 20.0);
}

TEST(CoarseCli, EvalOfTheExportedDataWritesTheDumpAndEnergies) {
  TempDir dir("delam-smoke-eval");
  const CommandOutput e =
      run_delam({"coarse", "export-lammps", kSmoke, "-o", (dir / "deck").string()});
  ASSERT_TRUE(e.result.ok()) << e.output;
  for (const char* f : {"sheet.data", "model.lmp", "in.coarse.lmp", "run.json", "scenario.toml"})
    EXPECT_TRUE(fs::exists(dir / "deck" / f)) << f;
  const CommandOutput r =
      run_delam({"coarse", "eval", kSmoke, "--data", (dir / "deck" / "sheet.data").string(), "-o",
                 (dir / "eval.dump").string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  // 24 x 28 lattice: E = 23*28 + 27*47 bonds, 3F - E = 3*27*46 - 1913 interior edges (quads).
  EXPECT_NE(r.output.find("672 particles, 1913 bonds, 1813 impropers"), std::string::npos)
      << r.output;
  const auto at = r.output.find("energy (eV): bond ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_LT(std::stod(r.output.substr(at + 18)), 1e-20);  // flat lattice: unstretched
  EXPECT_NE(r.output.find("adhesion 14.784 "), std::string::npos)
      << r.output;  // 672 x 0.001 eV/A x 22 A
  const auto frames = io::read_dump((dir / "eval.dump").string());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].columns,
            (std::vector<std::string>{"type", "x", "y", "z", "fx", "fy", "fz", "pe", "sxx", "syy",
                                      "szz", "sxy", "sxz", "syz"}));
  // Flat sheet above everything: the only force is the adhesion, -0.001 eV/A.
  for (double fz : dump_column(frames[0], "fz")) EXPECT_NEAR(fz, -0.001, 1e-12);
}

struct BadInput {
  std::string name;
  std::vector<std::string> args;  // {scenario} and {data} and {out} are substituted
  std::string scenario_text;      // written to bad.toml when not empty
  std::string data_text;          // written to bad.data when not empty
  std::string expect;             // fragment of the error line
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

std::string smoke_with(const std::string& from, const std::string& to) {
  std::string text = read_text(kSmoke);
  auto at = text.find(from);
  if (at == std::string::npos) return "(edit failed: " + from + ")";
  return text.replace(at, from.size(), to);
}

TEST_P(CliBadInput, OneLineErrorNonZeroExitAndNoOutput) {
  const BadInput& c = GetParam();
  TempDir dir("delam-smoke-bad");
  if (!c.scenario_text.empty()) write_text(dir / "bad.toml", c.scenario_text);
  if (!c.data_text.empty()) write_text(dir / "bad.data", c.data_text);
  std::vector<std::string> args;
  for (std::string a : c.args) {
    if (a == "{scenario}") a = c.scenario_text.empty() ? kSmoke : (dir / "bad.toml").string();
    if (a == "{data}") a = (dir / "bad.data").string();
    if (a == "{out}") a = (dir / "out").string();
    if (a == "{dump}") a = (dir / "out.dump").string();
    args.push_back(a);
  }
  const CommandOutput r = run_delam(args, dir.path());
  EXPECT_EQ(r.result.exit_code, 1) << r.output;
  const auto lines = lines_of(r.output);
  ASSERT_EQ(lines.size(), 1u) << r.output;
  EXPECT_EQ(lines[0].rfind("delam: error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(c.expect), std::string::npos) << lines[0] << "\n  lacks: " << c.expect;
  for (const char* left : {"out", "out.partial", "out.dump"})
    EXPECT_FALSE(fs::exists(dir / left)) << left;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

const std::string kGoodData = R"(t

4 atoms
1 atom types
2 bonds
1 bond types
0 impropers
1 improper types

-60 60 xlo xhi
-60 60 ylo yhi
0 30 zlo zhi

Atoms # molecular

1 1 1 0.0 0.0 25.0
2 1 1 5.0 0.0 25.0
3 1 1 2.5 4.3 25.0
4 1 1 7.5 4.3 25.0

Bonds

1 1 1 2
2 1 2 3
)";

std::string edit(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadInput{"unknown_key",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("layers = 1", "layrs = 1"),
                 "",
                 "bad.toml:8: sheet.layrs = 1: unknown key"},
        BadInput{"wrong_type",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("layers = 1", "layers = \"one\""),
                 "",
                 "bad.toml:8: sheet.layers = \"one\": expected an integer"},
        BadInput{"missing_key",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("size_nm = [12.0, 12.0]", ""),
                 "",
                 "sheet.size_nm: required key is missing"},
        BadInput{"negative_size",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("[12.0, 12.0]", "[12.0, -12.0]"),
                 "",
                 "bad.toml:7: sheet.size_nm = [ 12.0, -12.0 ]: sizes must be positive"},
        BadInput{"particle_off_sheet",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("[2.0, 0.0]", "[5.5, 0.0]"),
                 "",
                 "bad.toml:16: particles[1].center_nm = [ 5.5, 0.0 ]: particle (diameter 2 nm) is "
                 "off the"},
        BadInput{"overlapping",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("[2.0, 0.0]", "[-1.0, 0.5]"),
                 "",
                 "particles[1].center_nm = [ -1.0, 0.5 ]: overlaps particles[0]"},
        BadInput{"nucleus_outside",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 read_text(kSmoke) +
                     "\n[[nuclei]]\nfrom_nm = [-7.0, 1.0]\nto_nm = [0.0, 1.0]\nwidth_nm = 1.0\n",
                 "",
                 "nuclei[0].from_nm = [ -7.0, 1.0 ]: nucleus corner"},
        BadInput{"unstable_mass",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("layers = 1", "layers = 10"),
                 "",
                 "coarse.mass = 1: timestep 0.0005 ps is unstable for 10 layer(s)"},
        BadInput{"missing_scenario",
                 {"coarse", "run", "nowhere.toml", "-o", "{out}"},
                 "",
                 "",
                 "nowhere.toml: cannot open scenario file"},
        BadInput{"missing_data",
                 {"coarse", "eval", "{scenario}", "--data", "nowhere.data", "-o", "{dump}"},
                 "",
                 "",
                 "nowhere.data: cannot open LAMMPS data file"},
        BadInput{"malformed_data",
                 {"coarse", "eval", "{scenario}", "--data", "{data}", "-o", "{dump}"},
                 "",
                 edit(kGoodData, "2 1 1 5.0 0.0 25.0", "2 1 1 5.0 zero 25.0"),
                 "bad.data:17: expected a finite number y"},
        BadInput{"truncated_data",
                 {"coarse", "eval", "{scenario}", "--data", "{data}", "-o", "{dump}"},
                 "",
                 kGoodData.substr(0, kGoodData.find("4 1 1 7.5")),
                 "file ends inside the Atoms section (3 of 4 lines read)"},
        BadInput{"bond_to_missing_atom",
                 {"coarse", "eval", "{scenario}", "--data", "{data}", "-o", "{dump}"},
                 "",
                 edit(kGoodData, "2 1 2 3", "2 1 2 7"),
                 "bond 2 names atom 7, which is not in the Atoms section"},
        BadInput{"duplicate_ids",
                 {"coarse", "eval", "{scenario}", "--data", "{data}", "-o", "{dump}"},
                 "",
                 edit(kGoodData, "3 1 1 2.5", "2 1 1 2.5"),
                 "bad.data:18: Atoms: duplicate atom id 2"},
        // Issue 9: input classes that were hangs, overflows or misleading messages.
        BadInput{"scenario_is_a_directory",
                 {"coarse", "run", ".", "-o", "{out}"},
                 "",
                 "",
                 ".: is a directory, not a scenario file"},
        BadInput{"scenario_is_a_device",
                 {"scenario", "check", "/dev/zero"},
                 "",
                 "",
                 "/dev/zero: is a device, not a regular file (expected a scenario file)"},
        BadInput{"sheet_beyond_the_particle_limit",
                 {"coarse", "export-lammps", "{scenario}", "-o", "{out}"},
                 smoke_with("[12.0, 12.0]", "[1e7, 1e7]"),
                 "",
                 "would have 4.62e+14 particles"},
        BadInput{
            "over_dense_field",
            {"scenario", "check", "{scenario}"},
            read_text(kSmoke) + "\n[particle_field]\ndensity_per_um2 = 1e11\ndiameter_nm = 1.0\n",
            "",
            "particle_field.density_per_um2 = 100000000000.0: asks for"},
        BadInput{"absurd_diameter",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("diameter_nm = 2.0", "diameter_nm = 1e300"),
                 "",
                 "bad.toml:13: particles[0].diameter_nm = 1e+300: a particle 1e+300 nm across"},
        BadInput{"edge_band_line",
                 {"coarse", "run", "{scenario}", "-o", "{out}"},
                 smoke_with("edge_band_nm = 2.0", "edge_band_nm = 6.0"),
                 "",
                 "bad.toml:20: coarse.edge_band_nm = 6.0: the edge band leaves no interior"},
        BadInput{"zero_size_box",
                 {"coarse", "eval", "{scenario}", "--data", "{data}", "-o", "{dump}"},
                 "",
                 edit(kGoodData, "-60 60 ylo yhi", "0 0 ylo yhi"),
                 "bad.data:11: ylo yhi = 0 0: the box has zero extent along y"},
        BadInput{"atomic_style",
                 {"coarse", "eval", "{scenario}", "--data", "{data}", "-o", "{dump}"},
                 "",
                 "t\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # "
                 "atomic\n\n1 1 0.5 0.5 0.5\n",
                 "atom style atomic has no bonds or impropers"}),
    [](const auto& p) { return p.param.name; });

TEST(CoarseCli, RefusesANonEmptyOutputDirectory) {
  TempDir dir("delam-smoke-nonempty");
  fs::create_directories(dir / "out");
  write_text(dir / "out" / "keep.txt", "precious");
  const CommandOutput r =
      run_delam({"coarse", "run", kSmoke, "-o", (dir / "out").string(), "--steps", "10"});
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("output exists and is not empty"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(dir / "out" / "keep.txt"), "precious");
}

TEST(CoarseCli, RefusesAnUnwritableOutputDirectory) {
  TempDir dir("delam-smoke-unwritable");
  write_text(dir / "file", "a regular file, not a directory");
  const CommandOutput r =
      run_delam({"coarse", "run", kSmoke, "-o", (dir / "file" / "out").string(), "--steps", "10"});
  EXPECT_EQ(r.result.exit_code, 1);
  EXPECT_NE(r.output.find("cannot create output directory"), std::string::npos) << r.output;
  EXPECT_EQ(lines_of(r.output).size(), 1u) << r.output;
}

TEST(CoarseCli, UsageErrorsExitNonZero) {
  EXPECT_NE(run_delam({"coarse", "eval", kSmoke}).result.exit_code, 0);  // --data and -o missing
  EXPECT_NE(run_delam({"coarse", "frobnicate"}).result.exit_code, 0);
  EXPECT_NE(run_delam({"coarse", "run", kSmoke, "-o", "x", "--steps", "-5"}).result.exit_code, 0);
}

TEST(CoarseConstants, ScenarioCheckPrintsTheScaledSetTheStepBoundAndResolution) {
  TempDir dir("delam-check-coarsening");
  write_text(dir / "s.toml", R"(schema = 1
name = "t"
[sheet]
size_nm = [40.0, 40.0]
[[particles]]
center_nm = [-7.5, 0.0]
diameter_nm = 8.0
[coarse]
coarsening = 2
)");
  const CommandOutput out = run_delam({"scenario", "check", (dir / "s.toml").string()});
  ASSERT_TRUE(out.result.ok()) << out.output;
  EXPECT_NE(out.output.find("coarsening c = 2, lattice a' = c a = 10 A"), std::string::npos)
      << out.output;
  EXPECT_NE(out.output.find("mass 4 g/mol"), std::string::npos) << out.output;
  EXPECT_NE(out.output.find("timestep 0.001 ps, snapshot_interval 5000 steps (5 ps)"),
            std::string::npos)
      << out.output;
  EXPECT_NE(out.output.find("time step set by the sheet's bonds and bending"), std::string::npos)
      << out.output;
  EXPECT_NE(out.output.find("4.00 per smallest particle radius"), std::string::npos) << out.output;
}

}  // namespace
}  // namespace delam::test
