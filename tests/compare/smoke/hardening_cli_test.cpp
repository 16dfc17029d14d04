// Issue 9 through the delam CLI: `measure` / `compare` refuse absurd or unsafe values up front in
// one line (labels, NaN levels, negative steps, unknown models, unbounded registration ranges,
// unfinished runs), the plot helper's failures are one delam error line, and a sheet resting on
// its particles without touching the substrate is said plainly, with a stress figure that shows
// the whole sheet.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fixtures.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const char* const kPair = kSmokePairScenario;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

/// The command failed with exactly one output line, delam's error, starting with `prefix`.
void expect_one_line_error(const CommandOutput& out, const std::string& prefix) {
  EXPECT_FALSE(out.result.ok());
  const auto lines = lines_of(out.output);
  ASSERT_EQ(lines.size(), 1u) << out.output;
  EXPECT_EQ(lines[0].rfind("delam: error: " + prefix, 0), 0u) << lines[0];
  EXPECT_EQ(out.output.find("Traceback"), std::string::npos);
}

class CompareHardening : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("delam-smoke-hardening");
    write_text(dir_->path() / "pair.toml", kPair);
    // The reduced two-particle scenario as a trilayer (bending stiffness x27) rests on its
    // particles as a tent (the state of the main job's default, in small: lowest point 16.7 A);
    // the fast integrator gets there in seconds.
    std::string tent_toml =
        read_text(fs::path(DELAM_SOURCE_DIR) / "inputs/smoke-two-particles.toml");
    tent_toml.replace(tent_toml.find("layers = 1"), 10, "layers = 3");
    write_text(dir_->path() / "tent.toml", tent_toml);
    const auto cg = run_delam({"coarse", "run", "pair.toml", "-o", "cg", "--steps", "12000", "-q"},
                              dir_->path());
    const auto tent = run_delam(
        {"coarse", "run", "tent.toml", "-o", "tent", "--integrator", "fast", "-q"}, dir_->path());
    ready_ = cg.result.ok() && tent.result.ok();
    if (!ready_) ADD_FAILURE() << cg.output << tent.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path path(const std::string& name) { return dir_->path() / name; }
  static CommandOutput delam(const std::vector<std::string>& args) {
    return run_delam(args, dir_->path());
  }

  static inline TempDir* dir_ = nullptr;
  static inline bool ready_ = false;
};

TEST_F(CompareHardening, AbsurdValuesAreRefusedUpFrontInOneLine) {
  ASSERT_TRUE(ready_);
  expect_one_line_error(delam({"measure", "cg", "-o", "m1", "--label", "../../x"}),
                        "--label = ../../x: a label names");
  expect_one_line_error(delam({"measure", "cg", "-o", "m1", "--model", "atomistic-C"}),
                        "--model = atomistic-C: unknown model (known: coarse, coarse-lammps, "
                        "atomistic-A, atomistic-B, scalar)");
  EXPECT_FALSE(fs::exists(path("m1")));
  for (const char* v : {"nan", "inf", "-nan"}) {
    const auto out = delam({"measure", "cg", "-o", "m1", "--z-conformed", v});
    EXPECT_FALSE(out.result.ok()) << v;
    EXPECT_NE(out.output.find("not a finite number"), std::string::npos) << out.output;
  }
  for (const char* v : {"-1", "0", "nan"}) {
    const auto out = delam({"measure", "cg", "-o", "m1", "--profile-step", v});
    EXPECT_FALSE(out.result.ok()) << v;
    // One line naming the option, the value and what is allowed (above 0, finite).
    EXPECT_NE(out.output.find(std::string("--profile-step = ") + v), std::string::npos)
        << out.output;
    EXPECT_NE(out.output.find("allowed: above 0"), std::string::npos) << out.output;
  }
  EXPECT_FALSE(fs::exists(path("m1")));
}

TEST_F(CompareHardening, RegistrationRangesBeyondTheGridAreRefusedBeforeTheSearch) {
  ASSERT_TRUE(ready_);
  // Both ran until killed before.
  expect_one_line_error(
      delam({"compare", "cg", "cg", "-o", "c1", "--register", "--max-shift", "1e6", "-q"}),
      "--max-shift = 1000000 nm: beyond what the grid can produce");
  expect_one_line_error(
      delam({"compare", "cg", "cg", "-o", "c1", "--register", "--max-rotation", "1e6", "-q"}),
      "--max-rotation = 1000000 degrees: rotations repeat after 180 degrees");
  EXPECT_FALSE(fs::exists(path("c1")));
  // The widest allowed search finishes (a bounded coarse-to-fine search) and finds no motion.
  const auto ok = delam({"compare", "cg", "cg", "-o", "c2", "--register", "--max-shift", "13",
                         "--max-rotation", "180", "--no-plots", "-q"});
  ASSERT_TRUE(ok.result.ok()) << ok.output;
  const json m = json::parse(read_text(path("c2/metrics.json")));
  const json& reg = m["runs"][1]["registration"];
  EXPECT_NEAR(reg["tx_A"].get<double>(), 0, 0.5);
  EXPECT_NEAR(reg["ty_A"].get<double>(), 0, 0.5);
  EXPECT_NEAR(reg["theta_deg"].get<double>(), 0, 0.2);
}

TEST_F(CompareHardening, UnfinishedRunsNeedAllowIncompleteAndAreMarked) {
  ASSERT_TRUE(ready_);
  fs::copy(path("cg"), path("cg_running"), fs::copy_options::recursive);
  json manifest = json::parse(read_text(path("cg_running/run.json")));
  manifest["status"] = "running";
  write_text(path("cg_running/run.json"), manifest.dump(2));
  expect_one_line_error(delam({"measure", "cg_running", "-o", "m2", "-q"}), "");
  EXPECT_NE(delam({"measure", "cg_running", "-o", "m2"}).output.find("--allow-incomplete"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(path("m2")));
  const auto ok = delam({"measure", "cg_running", "-o", "m2", "--allow-incomplete", "--no-plots"});
  ASSERT_TRUE(ok.result.ok()) << ok.output;
  EXPECT_NE(ok.output.find("note: INCOMPLETE RUN"), std::string::npos) << ok.output;
  manifest["status"] = "complete";
  manifest["model"] = "coarse-native";
  write_text(path("cg_running/run.json"), manifest.dump(2));
  expect_one_line_error(delam({"measure", "cg_running", "-o", "m3", "-q"}), "");
  manifest["model"] = "coarse";
  manifest["outputs"]["final_dump"] = "../../../etc/passwd";
  write_text(path("cg_running/run.json"), manifest.dump(2));
  const auto out = delam({"measure", "cg_running", "-o", "m3", "-q"});
  expect_one_line_error(out, "");
  EXPECT_NE(out.output.find("outputs.final_dump = ../../../etc/passwd: the path leaves the run "
                            "directory"),
            std::string::npos)
      << out.output;
}

TEST_F(CompareHardening, PlotHelperFailuresAreOneDelamErrorLine) {
  ASSERT_TRUE(ready_);
  // plots.py itself: a file that is not its format ends in one line, not a traceback.
  write_text(path("bogus.h5"), "not hdf5");
  const auto direct =
      run_command({"/usr/bin/python3", std::string(DELAM_SOURCE_DIR) + "/compare/python/plots.py",
                   "measure", path("bogus.h5").string(), path("").string()});
  EXPECT_FALSE(direct.result.ok());
  const auto lines = lines_of(direct.output);
  ASSERT_EQ(lines.size(), 1u) << direct.output;
  EXPECT_EQ(lines[0].rfind("plots.py: ", 0), 0u) << lines[0];
  // Any helper that dies with a traceback: delam reports its last line, once.
  write_text(path("crash.py"), "def f():\n    raise RuntimeError('boom')\nf()\n");
  ::setenv("DELAM_PLOTS_SCRIPT", path("crash.py").c_str(), 1);
  const auto out = delam({"measure", "cg", "-o", "m4", "-q"});
  ::unsetenv("DELAM_PLOTS_SCRIPT");
  EXPECT_FALSE(out.result.ok());
  const auto l2 = lines_of(out.output);
  ASSERT_EQ(l2.size(), 1u) << out.output;
  EXPECT_EQ(l2[0].rfind("delam: error: ", 0), 0u) << l2[0];
  EXPECT_NE(l2[0].find("plotting failed"), std::string::npos) << l2[0];
  EXPECT_NE(l2[0].find("RuntimeError: boom"), std::string::npos) << l2[0];
  EXPECT_EQ(l2[0].find("Traceback"), std::string::npos) << l2[0];
  EXPECT_FALSE(fs::exists(path("m4")));
}

TEST_F(CompareHardening, ASheetThatNeverTouchesTheSubstrateIsSaidPlainly) {
  ASSERT_TRUE(ready_);
  const json summary = json::parse(read_text(path("tent/summary.json")));
  ASSERT_GT(summary["z_range_A"][0].get<double>(), 5.0) << "the scenario no longer makes a tent";
  for (const bool fixed : {false, true}) {
    const std::string out_dir = fixed ? "m_tent_fixed" : "m_tent";
    std::vector<std::string> args = {"measure", "tent", "-o", out_dir};
    if (fixed) args.insert(args.end(), {"--z-conformed", "1.0"});
    const auto out = delam(args);
    ASSERT_TRUE(out.result.ok()) << out.output;
    EXPECT_NE(out.output.find("NO SHEET ATTACHED: lowest point"), std::string::npos) << out.output;
    EXPECT_NE(out.output.find("not meaningful (null in metrics.json): ridges"), std::string::npos)
        << out.output;
    EXPECT_EQ(out.output.find("ridge(s);"), std::string::npos) << out.output;
    const json m = json::parse(read_text(path(out_dir + "/metrics.json")));
    EXPECT_EQ(m["sheet_attached"], false);
    EXPECT_TRUE(m["ridges"].is_null());
    EXPECT_TRUE(m["joined_particle_pairs"].is_null());
    EXPECT_GT(m["attachment"]["lowest_point_A"].get<double>(), 5.0);
    EXPECT_FALSE(m["attachment"]["not_meaningful"]["ridges"].get<std::string>().empty());
    // The stress figure shows the whole (lifted) sheet, not an all-masked canvas.
    ASSERT_TRUE(fs::exists(path(out_dir + "/stress_trace.png")));
    const auto check = run_command(
        {"/usr/bin/python3", "-c",
         "import sys, matplotlib.image as im, numpy as np\n"
         "a = im.imread(sys.argv[1])[..., :3]\n"
         "coloured = (np.abs(a - a.mean(axis=2, keepdims=True)).max(axis=2) > 0.05).mean()\n"
         "print('coloured', coloured)\n"
         "sys.exit(0 if coloured > 0.05 else 1)\n",
         path(out_dir + "/stress_trace.png").string()});
    EXPECT_TRUE(check.result.ok()) << check.output;
  }
  // An attached sheet keeps its wrinkle metrics.
  const auto ok = delam({"measure", "cg", "-o", "m_cg", "--no-plots"});
  ASSERT_TRUE(ok.result.ok()) << ok.output;
  EXPECT_EQ(ok.output.find("NO SHEET ATTACHED"), std::string::npos) << ok.output;
  const json m = json::parse(read_text(path("m_cg/metrics.json")));
  EXPECT_EQ(m["sheet_attached"], true);
  EXPECT_TRUE(m["ridges"].is_array());
}

// ---- one particle layout: a layout rotated by 30 degrees through every component -------------

/// particles.csv rows of one run: particle -> (x_nm, y_nm).
std::map<int, std::pair<double, double>> particle_rows(const fs::path& csv,
                                                       const std::string& run) {
  std::map<int, std::pair<double, double>> out;
  std::istringstream in(read_text(csv));
  std::string line;
  std::getline(in, line);  // header: run,particle,x_nm,y_nm,...
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (f.size() >= 4 && f[0] == run) out[std::stoi(f[1])] = {std::stod(f[2]), std::stod(f[3])};
  }
  return out;
}

TEST(RotatedLayout, GenerateRunMeasureCompareAllPutTheParticlesWhereTheyAre) {
  // The model-A open smoke scenario on a 6 x 6 nm sheet (1.4 k atoms, shorter stages) with two
  // 0.8 nm particles 2.4 nm apart and the layout rotated by 30 degrees: each centre moves 0.62 nm
  // (1.5 radii) from its listed place.
  if (::geteuid() == 0) {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  }
  TempDir dir("delam-smoke-rotated");
  std::string text = read_text(fs::path(DELAM_SOURCE_DIR) / "inputs/atomistic-A-open-smoke.toml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("name = \"atomistic-A-open-smoke\"", "name = \"rotated-30\"");
  replace("size_nm = [10.0, 10.0]", "size_nm = [6.0, 6.0]");
  replace("center_nm = [-0.75, 0.0]\ndiameter_nm = 0.6",
          "center_nm = [-1.2, 0.0]\ndiameter_nm = 0.8");
  replace("center_nm = [0.75, 0.0]\ndiameter_nm = 0.6",
          "center_nm = [1.2, 0.0]\ndiameter_nm = 0.8");
  replace("particle_rotation_deg = 10.0", "particle_rotation_deg = 30.0");
  replace("edge_band_nm = 2.0", "edge_band_nm = 1.0");
  replace("contact_max_steps = 6000", "contact_max_steps = 1500");
  replace("relax_max_steps = 8000", "relax_max_steps = 500");
  write_text(dir / "rotated.toml", text);
  const double c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
  const double want[2][2] = {{-1.2 * c30, -1.2 * s30}, {1.2 * c30, 1.2 * s30}};  // nm

  // generate: setup.json's spheres are the rotated centres
  const auto gen = run_delam({"atomistic", "generate", "rotated.toml", "-o", "atom"}, dir.path());
  ASSERT_TRUE(gen.result.ok()) << gen.output;
  const json setup = json::parse(read_text(dir / "atom/setup.json"));
  for (const json& sp : setup["spheres"]) {
    if (sp["image"].get<bool>()) continue;
    const int k = sp["particle"];
    EXPECT_NEAR(sp["center_A"][0].get<double>(), 10 * want[k][0], 1e-9);
    EXPECT_NEAR(sp["center_A"][1].get<double>(), 10 * want[k][1], 1e-9);
  }
  // run (AIREBO, 1.4 k atoms, 2 ranks) and the coarse model on the same scenario
  const auto run = run_delam({"atomistic", "run", "atom", "--np", "2", "-q"}, dir.path());
  ASSERT_TRUE(run.result.ok()) << run.output;
  const auto cg =
      run_delam({"coarse", "run", "rotated.toml", "-o", "cg", "--steps", "6000", "-q"}, dir.path());
  ASSERT_TRUE(cg.result.ok()) << cg.output;
  const json summary = json::parse(read_text(dir / "cg/summary.json"));
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(summary["particles"][k]["center_nm"][0].get<double>(), want[k][0], 1e-12);
    EXPECT_NEAR(summary["particles"][k]["center_nm"][1].get<double>(), want[k][1], 1e-12);
  }

  // measure: the particles, caps and the sheet's highest points are on the rotated centres
  for (const std::string r : {"atom", "cg"}) {
    const auto m = run_delam({"measure", r, "-o", "m_" + r}, dir.path());
    ASSERT_TRUE(m.result.ok()) << m.output;
    const auto rows = particle_rows(dir / ("m_" + r) / "particles.csv", r);
    ASSERT_EQ(rows.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(rows.at(k).first, want[k][0], 1e-9) << r;
      EXPECT_NEAR(rows.at(k).second, want[k][1], 1e-9) << r;
    }
    // Read the caps and heights back from measure.h5 with h5py (what users open it with).
    const auto check = run_command(
        {"/usr/bin/python3", "-c",
         "import sys, h5py, numpy as np\n"
         "f = h5py.File(sys.argv[1], 'r'); run = f['runs'][sys.argv[2]]\n"
         "x = f['grid/x_A'][:]; y = f['grid/y_A'][:]; X, Y = np.meshgrid(x, y)\n"
         "caps = run['caps'][:].astype(bool); h = run['height_A'][:]\n"
         "c = run['particles/center_nm'][:].reshape(-1, 2) * 10\n"
         "R = run['particles/diameter_nm'][:] * 5\n"
         "d = np.min([np.hypot(X - cx, Y - cy) - r for (cx, cy), r in zip(c, R)], axis=0)\n"
         "print('caps', caps.sum(), 'off the particles', (caps & (d > "
         "float(f['grid'].attrs['dx_A']))).sum())\n"
         "hi = [np.nanmax(np.where(np.hypot(X - cx, Y - cy) < r, h, np.nan)) for (cx, cy), r in "
         "zip(c, R)]\n"
         "print('height over the particles', hi, 'max', np.nanmax(h))\n"
         "ok = caps.sum() > 0 and (caps & (d > float(f['grid'].attrs['dx_A']))).sum() == 0\n"
         "ok = ok and all(v > 0.8 * np.nanmax(h) for v in hi)\n"
         "sys.exit(0 if ok else 1)\n",
         (dir / ("m_" + r) / "measure.h5").string(), r});
    EXPECT_TRUE(check.result.ok()) << r << ": " << check.output;
  }
  // compare: one scenario, the same layout for both (exit 2 = a tolerance failed, a finding)
  const auto c = run_delam({"compare", "cg", "atom", "-o", "cmp", "--no-plots"}, dir.path());
  EXPECT_TRUE(c.result.ok() || c.result.exit_code == 2) << c.output;
  const auto a = particle_rows(dir / "cmp/particles.csv", "cg"),
             b = particle_rows(dir / "cmp/particles.csv", "atom");
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(a.at(k).first, b.at(k).first, 1e-9);
    EXPECT_NEAR(a.at(k).second, b.at(k).second, 1e-9);
  }
  std::fprintf(stderr, "%s\n", c.output.c_str());
}

}  // namespace
}  // namespace delam::test
