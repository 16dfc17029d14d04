// `delam measure` and `delam compare` end to end on real runs (reduced size): the native coarse
// model and its exported LAMMPS deck run by lmp, measured and compared; every bad-input path
// gives a one-line error, a non-zero exit and no half-written output directory; and the
// coarse-vs-atomistic comparison of one scenario once an atomistic-A run directory is given.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "delam/io/hdf5.hpp"
#include "fixtures.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kSteps = 12000;

const char* const kScenario = kSmokePairScenario;

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == "\x89PNG\r\n\x1a\n" && fs::file_size(p) > 5000;
}

json read_json(const fs::path& p) { return json::parse(read_text(p)); }

/// The native run and the exported deck run by LAMMPS, made once for the suite.
class CompareSmoke : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("delam-smoke-compare");
    write_text(dir_->path() / "pair.toml", kScenario);
    const auto cg = run_delam(
        {"coarse", "run", "pair.toml", "-o", "cg", "--steps", std::to_string(kSteps), "-q"},
        dir_->path());
    const auto ex = run_delam({"coarse", "export-lammps", "pair.toml", "-o", "deck"}, dir_->path());
    ready_ = cg.result.ok() && ex.result.ok();
    if (!ready_) {
      ADD_FAILURE() << cg.output << ex.output;
      return;
    }
    const auto lmp =
        run_lammps(dir_->path() / "deck", "in.coarse.lmp",
                   {"-var", "maxsteps", std::to_string(kSteps), "-log", "none", "-screen", "none"});
    ready_ = lmp.result.ok();
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path path(const std::string& name) { return dir_->path() / name; }

  static inline TempDir* dir_ = nullptr;
  static inline bool ready_ = false;
};

TEST_F(CompareSmoke, MeasureACoarseRunDirectory) {
  ASSERT_TRUE(ready_);
  const auto out = run_delam({"measure", "cg", "-o", "m_cg"}, dir_->path());
  ASSERT_TRUE(out.result.ok()) << out.output;
  for (const char* f : {"measure.h5", "metrics.json", "ridges.csv", "particles.csv", "nuclei.csv",
                        "profiles.csv", "stress_slices.csv"})
    EXPECT_TRUE(fs::exists(path("m_cg") / f)) << f;
  for (const char* f : {"height.png", "profiles.png", "stress_trace.png"})
    EXPECT_TRUE(is_png(path("m_cg") / f)) << f;
  const json m = read_json(path("m_cg/metrics.json"));
  // Exactly the names the issue lists (units in the names).
  for (const char* k : {"z_conformed_A", "delaminated_fraction", "max_height_A", "center_height_A",
                        "ridges", "ridges_per_particle", "joined_particle_pairs", "nuclei",
                        "nuclei_joined", "edge_contraction_nm"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m["format"], "delam-metrics");
  EXPECT_EQ(m["version"], 1);
  // The CG sheet rests ~1 A above the plane (wall range 1 A, pushed by 0.01 eV/A against 2 eV/A^2).
  EXPECT_NEAR(m["z_conformed_A"].get<double>(), 1.0 - 0.01 / 2, 1e-3);
  // A tent over the two 2.4 nm particles joins them; its top is the particles' top within the
  // indentation of the soft indenter.
  EXPECT_EQ(m["joined_particle_pairs"], json::parse("[[0, 1]]"));
  EXPECT_GT(m["max_height_A"].get<double>(), 18);
  EXPECT_LT(m["max_height_A"].get<double>(), 24 + 1);
  EXPECT_GT(m["center_height_A"].get<double>(), 15)
      << "the sheet is suspended between the particles";
  EXPECT_GT(m["delaminated_fraction"].get<double>(), 0.2);
  EXPECT_EQ(m["edge_contraction_nm"].size(), 4u);
  EXPECT_GT(m["edge_contraction_nm"][2].get<double>(), 0.1)
      << "the y edges are pulled in by the tent along x";
  EXPECT_EQ(m["nuclei"].size(), 0u);
  ASSERT_TRUE(m["stress"].is_object());
  EXPECT_GT(m["stress"]["trace_max_GPa"].get<double>(), 1) << "tension over the particles";
  // The HDF5 file carries the versioned layout.
  io::h5::Node f = io::h5::open_file(path("m_cg/measure.h5"));
  EXPECT_EQ(f.attr_string("format"), "delam-measure");
  std::vector<std::uint64_t> dims;
  f.read_doubles("runs/cg/height_A", &dims);
  EXPECT_EQ(dims.size(), 2u);
  EXPECT_EQ(f.read_string("runs/cg/metrics_json").find("\"z_conformed_A\""),
            read_text(path("m_cg/metrics.json")).find("\"z_conformed_A\""));
}

TEST_F(CompareSmoke, CoarseRunAndItsLammpsDeckAgreeNumberForNumber) {
  ASSERT_TRUE(ready_);
  const auto out =
      run_delam({"compare", "cg", "deck", "-o", "cmp", "--tol", "height.rmse_A=0.001", "--tol",
                 "height.max_abs_dh_A=0.01", "--tol", "metrics.z_conformed_A=1e-4"},
                dir_->path());
  ASSERT_TRUE(out.result.ok()) << out.output;
  EXPECT_NE(out.output.find("verdict: PASS"), std::string::npos) << out.output;
  const json s = read_json(path("cmp/scores.json"));
  EXPECT_TRUE(s["pass"].get<bool>());
  const json& p = s["pairs"][0];
  EXPECT_EQ(p["reference"], "cg");
  EXPECT_EQ(p["other"], "deck");
  EXPECT_LT(p["field"]["rmse_A"].get<double>(), 1e-3);
  EXPECT_GT(p["field"]["pearson_r"].get<double>(), 0.999999);
  EXPECT_NEAR(p["field"]["common_fraction"].get<double>(), 1.0, 1e-12);
  for (const char* f : {"heights.png", "difference.png", "profiles.png", "stress_trace.png"})
    EXPECT_TRUE(is_png(path("cmp") / f)) << f;
  const json m = read_json(path("cmp/metrics.json"));
  ASSERT_EQ(m["runs"].size(), 2u);
  EXPECT_EQ(m["runs"][1]["run"]["model"], "coarse-lammps");
  // Profiles of both runs on the same samples.
  const std::string csv = read_text(path("cmp/profiles.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "profile,s_nm,x_nm,y_nm,h_A:cg,trace_GPa:cg,h_A:deck,trace_GPa:deck");
  EXPECT_NE(csv.find("\nparallel_0_1,"), std::string::npos);
  EXPECT_NE(csv.find("\nperpendicular_0_1,"), std::string::npos);
  io::h5::Node f = io::h5::open_file(path("cmp/compare.h5"));
  EXPECT_EQ(f.attr_string("format"), "delam-compare");
  EXPECT_TRUE(f.exists("differences/deck_minus_cg"));
}

TEST_F(CompareSmoke, DifferentStatesFailWithTheListOfFailuresAndExitStatus2) {
  ASSERT_TRUE(ready_);
  // The deck's trajectory, frame 0 = the flat start, against the settled CG run.
  const auto out = run_delam({"compare", "cg", "deck/traj.dump", "--frame", "0", "--scenario",
                              "pair.toml", "-o", "fail", "--no-plots"},
                             dir_->path());
  EXPECT_EQ(out.result.exit_code, 2) << out.output;
  EXPECT_NE(out.output.find("verdict: FAIL"), std::string::npos) << out.output;
  EXPECT_NE(out.output.find("failed: traj vs cg: height.rmse_A"), std::string::npos) << out.output;
  const json s = read_json(path("fail/scores.json"));
  EXPECT_FALSE(s["pass"].get<bool>());
  EXPECT_FALSE(s["failures"].empty());
  // A complete output directory even though the verdict is FAIL.
  EXPECT_TRUE(fs::exists(path("fail/compare.h5")));
  EXPECT_FALSE(fs::exists(path("fail.partial")));
}

TEST_F(CompareSmoke, RegistrationRecoversAShiftedFrame) {
  ASSERT_TRUE(ready_);
  // The CG final state shifted by 1.5 A across the tent, as a user's dump in another frame. (The
  // tent runs along x, so a shift along it is barely observable: only y is checked here; the
  // unit and xval tests register fields with structure in every direction.)
  std::string dump = read_text(path("cg/final.dump"));
  std::istringstream in(dump);
  std::string line, out_text;
  int n = 0;
  bool atoms = false;
  while (std::getline(in, line)) {
    ++n;
    if (atoms) {
      std::istringstream f(line);
      std::int64_t id, type;  // coarse dumps: id type x y z ...
      double x, y, rest;
      f >> id >> type >> x >> y;
      out_text += fmt::format("{} {} {:.12g} {:.12g}", id, type, x, y - 1.5);
      while (f >> rest) out_text += fmt::format(" {:.12g}", rest);
      out_text += "\n";
      continue;
    }
    if (n == 6) line = "-120 120";  // x bounds wide enough for the shifted sheet
    if (n == 7) line = "-120 120";
    if (line.rfind("ITEM: ATOMS", 0) == 0) atoms = true;
    out_text += line + "\n";
  }
  write_text(path("shifted.dump"), out_text);
  const auto out = run_delam({"compare", "cg", "shifted.dump", "--scenario", "pair.toml",
                              "--register", "--max-shift", "1", "-o", "reg", "--no-plots"},
                             dir_->path());
  ASSERT_TRUE(out.result.ok()) << out.output;
  const json m = read_json(path("reg/metrics.json"));
  const json& r = m["runs"][1]["registration"];
  EXPECT_NEAR(r["ty_A"].get<double>(), 1.5, 0.3);
  EXPECT_NEAR(r["theta_deg"].get<double>(), 0.0, 0.5);
  EXPECT_LT(r["rms_after_A"].get<double>(), 0.5 * r["rms_before_A"].get<double>());
}

TEST_F(CompareSmoke, BadInputGivesOneLineErrorsAndNoHalfWrittenDirectory) {
  ASSERT_TRUE(ready_);
  const fs::path d = dir_->path();
  auto expect_error = [&](const std::vector<std::string>& args, const std::string& out_dir,
                          const std::vector<std::string>& parts) {
    const auto r = run_delam(args, d);
    EXPECT_NE(r.result.exit_code, 0) << r.output;
    EXPECT_NE(r.result.exit_code, 2) << "2 means a completed comparison that failed";
    // Progress lines may precede it; the error is the last line, and the only one.
    std::string msg = r.output;
    while (!msg.empty() && msg.back() == '\n') msg.pop_back();
    msg = msg.substr(msg.rfind('\n') == std::string::npos ? 0 : msg.rfind('\n') + 1);
    EXPECT_EQ(msg.rfind("delam: error: ", 0), 0u) << r.output;
    EXPECT_EQ(r.output.find("delam: error: "), r.output.rfind("delam: error: ")) << r.output;
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    EXPECT_FALSE(fs::exists(d / out_dir)) << out_dir << " must not exist";
    EXPECT_FALSE(fs::exists(d / (out_dir + ".partial"))) << "no staging left behind";
  };
  const std::string good = read_text(d / "cg/final.dump");
  // Truncated frame.
  write_text(d / "trunc.dump", good.substr(0, good.size() / 2));
  expect_error({"measure", "trunc.dump", "--scenario", "pair.toml", "-o", "o1"}, "o1",
               {"trunc.dump:", "truncated"});
  // A raw file without its scenario.
  expect_error({"measure", "cg/final.dump", "-o", "o2"}, "o2", {"final.dump", "--scenario"});
  // NaN coordinates and a missing coordinate column.
  {
    std::string t = good;
    const auto p = t.find('\n', t.find("ITEM: ATOMS")) + 1;
    const auto q = t.find(' ', t.find(' ', p) + 1) + 1;  // the third field (id type x)
    t.replace(q, t.find(' ', q) - q, "nan");
    write_text(d / "nan.dump", t);
  }
  expect_error({"measure", "nan.dump", "--scenario", "pair.toml", "-o", "o3"}, "o3",
               {"nan.dump:10", "non-finite", "column x"});
  {
    std::string t = good;
    t.replace(t.find("ITEM: ATOMS id type x y z"), 25, "ITEM: ATOMS id type x y q");
    write_text(d / "noz.dump", t);
  }
  expect_error({"measure", "noz.dump", "--scenario", "pair.toml", "-o", "o4"}, "o4",
               {"noz.dump:9", "coordinate columns"});
  // Zero atoms.
  write_text(d / "zero.dump",
             "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS mm mm mm\n0 1\n0 1\n0 "
             "1\nITEM: ATOMS id x y z\n");
  expect_error({"measure", "zero.dump", "--scenario", "pair.toml", "-o", "o5"}, "o5",
               {"zero.dump:4", "zero atoms"});
  // The atom count of another scenario.
  write_text(d / "big.toml", std::string(kScenario).replace(
                                 std::string(kScenario).find("[14.0, 14.0]"), 12, "[16.0, 14.0]"));
  expect_error(
      {"measure", "cg/final.dump", "--scenario", "big.toml", "--model", "coarse", "-o", "o6"}, "o6",
      {"final.dump:4", "896 particles", "lattice of"});
  // The same count, but particles where the scenario has none: the sheet passes through them.
  write_text(d / "moved.toml", std::string(kScenario).replace(
                                   std::string(kScenario).find("[-3.0, 0.0]"), 11, "[0.0, 1.5]"));
  expect_error({"measure", "cg/final.dump", "--scenario", "moved.toml", "-o", "o7"}, "o7",
               {"final.dump:", "inside particles[0]", "particle layout"});
  // An output directory that is not empty is left alone.
  fs::create_directories(d / "full");
  write_text(d / "full/keep.txt", "mine");
  const auto r = run_delam({"measure", "cg", "-o", "full"}, d);
  EXPECT_NE(r.result.exit_code, 0);
  EXPECT_NE(r.output.find("not empty"), std::string::npos) << r.output;
  EXPECT_EQ(read_text(d / "full/keep.txt"), "mine");
  // A tolerance file with an unknown key.
  write_text(d / "tol.toml", "format = \"delam-tolerances\"\nversion = 1\n[height]\nrmse = 1\n");
  expect_error({"compare", "cg", "deck", "--tolerances", "tol.toml", "-o", "o8"}, "o8",
               {"tol.toml:4", "height.rmse", "unknown key"});
  // An exported deck that was never run.
  ASSERT_TRUE(run_delam({"coarse", "export-lammps", "pair.toml", "-o", "deck2"}, d).result.ok());
  expect_error({"measure", "deck2", "-o", "o9"}, "o9",
               {"deck2/run.json", "final_dump = final.dump", "not found", "lmp -in"});
  // Runs of different scenarios.
  fs::create_directories(d / "other");
  for (const char* f : {"run.json", "final.dump"}) fs::copy_file(d / "deck" / f, d / "other" / f);
  write_text(
      d / "other/scenario.toml",
      std::string(kScenario).replace(std::string(kScenario).find("smoke-pair"), 10, "other-pair"));
  expect_error({"compare", "cg", "other", "-o", "o10"}, "o10",
               {"other/scenario.toml", "\"other-pair\"", "is not scenario"});
  // Figures that cannot be made: the whole output is discarded.
  {
    std::vector<std::string> argv{
        "/usr/bin/env", "DELAM_PYTHON=/bin/false", DELAM_BINARY, "measure", "cg", "-o", "o11"};
    const auto pr = run_command(argv, d);
    EXPECT_NE(pr.result.exit_code, 0);
    EXPECT_NE(pr.output.find("plotting failed"), std::string::npos) << pr.output;
    EXPECT_FALSE(fs::exists(d / "o11"));
    EXPECT_FALSE(fs::exists(d / "o11.partial"));
  }
}

// ---- coarse vs atomistic, end to end (needs an atomistic-A smoke run directory) ----
//
// DELAM_ATOMISTIC_A_RUN=<dir>: a delam run directory of model "atomistic-A" (run.json with
// outputs.final_dump naming a LAMMPS dump sorted by id with id type x y z (or xu yu zu) and
// c_stress[1..6] in bar*A^3; scenario.toml; sheet atoms of type 1). The test runs the CG model
// on the same scenario, measures both and compares them with the default tolerances.
TEST(CoarseVsAtomistic, TwoParticleScenarioMeasuredAndComparedEndToEnd) {
  const char* env = std::getenv("DELAM_ATOMISTIC_A_RUN");
  if (!env || !*env)
    GTEST_SKIP() << "set DELAM_ATOMISTIC_A_RUN to an atomistic-A smoke run directory (see the "
                    "comment above)";
  const fs::path atom = fs::absolute(env);
  ASSERT_TRUE(fs::exists(atom / "run.json")) << atom;
  TempDir dir("delam-smoke-cg-vs-atomistic");
  const char* steps = std::getenv("DELAM_SMOKE_CG_STEPS");
  const auto cg = run_delam({"coarse", "run", (atom / "scenario.toml").string(), "-o", "cg",
                             "--steps", steps && *steps ? steps : "20000", "-q"},
                            dir.path());
  ASSERT_TRUE(cg.result.ok()) << cg.output;
  const auto m = run_delam({"measure", atom.string(), "-o", "m_atomistic"}, dir.path());
  ASSERT_TRUE(m.result.ok()) << m.output;
  const json am = read_json(dir / "m_atomistic/metrics.json");
  EXPECT_EQ(am["run"]["model"], "atomistic-A");
  EXPECT_NE(am["run"]["triangulation"].get<std::string>().find("Delaunay"), std::string::npos);
  EXPECT_GT(am["z_conformed"]["contact_fraction"].get<double>(), 0.25)
      << "the atomistic sheet lies on the wall";
  EXPECT_GT(am["z_conformed_A"].get<double>(), 0.5);
  EXPECT_LT(am["z_conformed_A"].get<double>(), 5.0);
  EXPECT_TRUE(am["stress"].is_object()) << "atomistic stress/atom over the per-atom volume";
  const auto c = run_delam({"compare", "cg", atom.string(), "-o", "cmp"}, dir.path());
  EXPECT_TRUE(c.result.exit_code == 0 || c.result.exit_code == 2) << c.output;
  const json s = read_json(dir / "cmp/scores.json");
  EXPECT_GT(s["pairs"][0]["field"]["common_fraction"].get<double>(), 0.5);
  EXPECT_TRUE(std::isfinite(s["pairs"][0]["field"]["rmse_A"].get<double>()));
  for (const char* f : {"heights.png", "difference.png", "profiles.png"})
    EXPECT_TRUE(is_png(dir / "cmp" / f)) << f;
}

}  // namespace
}  // namespace delam::test
