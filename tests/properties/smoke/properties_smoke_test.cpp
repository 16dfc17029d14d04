// delam properties / calibrate end to end (CLI): complete outputs, and the bad-input paths (one
// line, non-zero exit, nothing left behind).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;

const std::string kSmoke = std::string(DELAM_SOURCE_DIR) + "/inputs/smoke-two-particles.toml";

TEST(PropertiesCli, CoarseModelsWriteJsonTableAndFiguresAtomically) {
  TempDir dir("delam-smoke-properties");
  const fs::path out = dir / "props";
  const CommandOutput r = run_delam(
      {"properties", kSmoke, "-o", out.string(), "--models", "coarse,coarse-lammps", "-q"});
  ASSERT_TRUE(r.result.ok()) << r.output;
  EXPECT_NE(r.output.find("E2D (N/m)"), std::string::npos) << r.output;
  for (const char* f : {"properties.json", "table.txt", "elastic.png", "bending.png",
                        "adhesion.png", "scenario.toml"}) {
    ASSERT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  }
  EXPECT_TRUE(fs::exists(out / "lammps" / "coarse-lammps" / "elastic" / "in.elastic.lmp"));
  EXPECT_FALSE(fs::exists(dir / "props.partial"));
  std::ifstream in(out / "properties.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "delam-properties");
  EXPECT_EQ(j["version"], 1);
  const auto& cg = j["models"]["coarse"];
  EXPECT_NEAR(cg["elastic"]["E2D_eV_per_A2"].get<double>(),
              cg["closed_form"]["E2D_eV_per_A2"].get<double>(),
              1e-6 * cg["closed_form"]["E2D_eV_per_A2"].get<double>());
  EXPECT_FALSE(cg["adhesion"]["finite_work_of_adhesion"].get<bool>());
  EXPECT_TRUE(cg["adhesion"]["work_of_adhesion_J_per_m2"].is_null());
  EXPECT_GT(cg["adhesion"]["height_for_model_A_work_A"].get<double>(), 100.0);
  EXPECT_LT(j["models"]["coarse-lammps"]["agreement_with_native_relative"]["kappa"].get<double>(),
            1e-6);

  // an existing, non-empty output directory is refused before any work
  const CommandOutput again =
      run_delam({"properties", kSmoke, "-o", out.string(), "--models", "coarse", "-q"});
  EXPECT_FALSE(again.result.ok());
  EXPECT_NE(again.output.find("delam: error:"), std::string::npos) << again.output;
}

TEST(PropertiesCli, BadModelsAndMultilayerAtomisticAreOneLineErrors) {
  TempDir dir("delam-smoke-properties-bad");
  const CommandOutput bad =
      run_delam({"properties", kSmoke, "-o", (dir / "x").string(), "--models", "coarse,C"});
  EXPECT_FALSE(bad.result.ok());
  EXPECT_NE(bad.output.find("unknown model 'C'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "x"));
  EXPECT_FALSE(fs::exists(dir / "x.partial"));
  std::string text = read_text(kSmoke);
  text.replace(text.find("layers = 1"), 10, "layers = 2");
  write_text(dir / "two-layers.toml", text);
  const CommandOutput ml = run_delam({"properties", (dir / "two-layers.toml").string(), "-o",
                                      (dir / "y").string(), "--models", "A"});
  EXPECT_FALSE(ml.result.ok());
  EXPECT_NE(ml.output.find("sheet.layers = 2"), std::string::npos) << ml.output;
  EXPECT_FALSE(fs::exists(dir / "y.partial"));
}

TEST(CalibrateCli, WritesTheCalibratedScenarioOnceAndRefusesToOverwrite) {
  TempDir dir("delam-smoke-calibrate");
  const nlohmann::json p = {
      {"format", "delam-properties"},
      {"version", 1},
      {"models",
       {{"B",
         {{"elastic", {{"E2D_eV_per_A2", 17.4}, {"poisson_xy", 0.36}, {"C11_eV_per_A2", 20.0}}},
          {"bending", {{"kappa_eV", 0.97}}},
          {"adhesion",
           {{"work_of_adhesion_eV_per_A2", 0.2187},
            {"equilibrium_height_A", 1.83},
            {"range_A", 0.52}}}}}}}};
  write_text(dir / "p.json", p.dump());
  const fs::path out = dir / "cal.toml";
  const CommandOutput r = run_delam({"calibrate", kSmoke, "--to", "B", "--properties",
                                     (dir / "p.json").string(), "-o", out.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  const std::string text = read_text(out);
  for (const char* key : {"adhesion = 'lj'", "adhesion_lj_epsilon", "adhesion_lj_sigma",
                          "adhesion_lj_cutoff", "k_stretch", "k_bend", "Poisson"})
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
  EXPECT_NE(r.output.find("not matched"), std::string::npos) << r.output;
  const CommandOutput again = run_delam({"calibrate", kSmoke, "--to", "B", "--properties",
                                         (dir / "p.json").string(), "-o", out.string()});
  EXPECT_FALSE(again.result.ok());
  EXPECT_NE(again.output.find("never overwrites"), std::string::npos) << again.output;
  EXPECT_EQ(read_text(out), text);
}

}  // namespace
}  // namespace delam::test
