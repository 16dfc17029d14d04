// Study files: expansion into cases and comparisons, and every refusal naming file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "delam/common/error.hpp"
#include "delam/scenario/scenario.hpp"
#include "delam/study/study.hpp"

namespace {
using delam::study::parse_study;

const std::string kBase = R"(
[scenario]
schema = 1
name = "base"
[scenario.sheet]
size_nm = [20.0, 20.0]
[[scenario.particles]]
center_nm = [-3.0, 0.0]
diameter_nm = 2.0
[[scenario.particles]]
center_nm = [3.0, 0.0]
diameter_nm = 2.0
[scenario.coarse]
edge_band_nm = 2.0
)";

std::string study(const std::string& head, const std::string& tail = "") {
  return "schema = 1\nname = \"s\"\n" + head + kBase + tail;
}

/// The error message of parsing `text`, or "" when it parses.
std::string error_of(const std::string& text) {
  try {
    (void)parse_study(text, "study.toml", ".");
  } catch (const delam::Error& e) {
    return e.what();
  }
  return "";
}

TEST(StudyFile, CrossedAxesExpandIntoNamedCasesWithValidScenarios) {
  const auto st = parse_study(
      study("models = [\"coarse\"]\n",
            "[axes]\nsheet.boundary = [\"open\", \"periodic\"]\nsheet.layers = [1, 2, 5]\n"
            "\"particles[1].center_nm\" = { values = [[5.0, 0.0], [8.0, 0.0]], labels = [\"s8\", "
            "\"s11\"] }\n"),
      "study.toml", ".");
  ASSERT_EQ(st.cases.size(), 12u);
  EXPECT_EQ(st.cases.front().name, "open-layers1-s8");
  EXPECT_EQ(st.cases.back().name, "periodic-layers5-s11");
  const auto sc = delam::scenario::parse_scenario(st.cases.back().scenario_text, "case");
  EXPECT_EQ(sc.name, "periodic-layers5-s11");
  EXPECT_EQ(sc.sheet.layers, 5);
  EXPECT_EQ(sc.sheet.boundary, delam::scenario::Boundary::periodic);
  EXPECT_DOUBLE_EQ(sc.particles[1].center_nm.x, 8.0);
  EXPECT_DOUBLE_EQ(sc.particles[0].center_nm.x, -3.0);
}

TEST(StudyFile, ZippedAxesPairValues) {
  const auto st = parse_study(study("models = [\"coarse\"]\ncombine = \"zip\"\n",
                                    "[axes]\nsheet.layers = [1, 2]\ncoarse.mass = [1.0, 2.0]\n"),
                              "study.toml", ".");
  ASSERT_EQ(st.cases.size(), 2u);
  EXPECT_EQ(st.cases[1].name, "layers2-mass2");
  EXPECT_DOUBLE_EQ(delam::scenario::parse_scenario(st.cases[1].scenario_text, "c").coarse.mass,
                   2.0);
  EXPECT_NE(error_of(study("models = [\"coarse\"]\ncombine = \"zip\"\n",
                           "[axes]\nsheet.layers = [1, 2]\ncoarse.mass = [1.0, 2.0, 3.0]\n"))
                .find("study.toml:21: axes.coarse.mass"),
            std::string::npos);
}

TEST(StudyFile, WithinCaseAndAcrossCaseComparisonsExpand) {
  const auto st = parse_study(
      study("models = [\"coarse\", \"coarse-lammps\", \"A\"]\n",
            "[axes]\nsheet.boundary = [\"open\", \"periodic\"]\nsheet.layers = [1, 2]\n"
            "[[comparison]]\nname = \"native-vs-deck\"\nmodels = [\"coarse\", \"coarse-lammps\"]\n"
            "[comparison.tolerances]\n\"height.rmse_A\" = 0.01\n"
            "[[comparison]]\nname = \"bc\"\nmodel = \"A\"\nacross = \"sheet.boundary\"\nvalues = "
            "[\"open\", \"periodic\"]\n"
            "required = false\nreason = \"a finding\"\n"),
      "study.toml", ".");
  ASSERT_EQ(st.comparisons.size(), 6u);
  EXPECT_EQ(st.comparisons[0].id, "native-vs-deck.open-layers1");
  EXPECT_EQ(st.comparisons[0].tolerances, std::vector<std::string>{"height.rmse_A=0.01"});
  EXPECT_EQ(st.comparisons[4].id, "bc.layers1");
  EXPECT_EQ(st.comparisons[4].reference.id(), "open-layers1/A");
  EXPECT_EQ(st.comparisons[4].other.id(), "periodic-layers1/A");
  EXPECT_FALSE(st.comparisons[4].required);
  // Model A's run uses the case scenario (atomistic.model defaults to "A").
  EXPECT_EQ(st.cases[0].model_scenarios.at("A"), st.cases[0].scenario_text);
}

TEST(StudyFile, ModelBGetsAScenarioVariantAndCannotRunAnLjWallCase) {
  const auto st = parse_study(study("models = [\"B\"]\n"), "study.toml", ".");
  EXPECT_EQ(
      delam::scenario::parse_scenario(st.cases[0].model_scenarios.at("B"), "b").atomistic.model,
      delam::scenario::AtomisticModel::silicon);
  const std::string e =
      error_of(study("models = [\"coarse\", \"B\"]\n", "[scenario.atomistic.lj]\ncutoff = 4.0\n"));
  EXPECT_NE(e.find("study.toml:3: models"), std::string::npos) << e;
  EXPECT_NE(e.find("model B cannot run case s"), std::string::npos) << e;
}

TEST(StudyFile, RefusalsNameFileLineAndKey) {
  const std::string models = "models = [\"coarse\"]\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {study(models + "colour = 1\n"), "study.toml:4: colour = 1: unknown key"},
      {study(models, "[axes]\nsheet.boundry = [\"open\"]\n"),
       "study.toml:19: axes.sheet.boundry = [\"open\"]: not a key of the scenario schema"},
      {study(models, "[axes]\n\"particles[2].center_nm\" = [[1.0, 1.0]]\n"),
       "the base scenario has 2 [[particles]]"},
      {study(models, "[axes]\nsheet.layers = [1, 0]\n"),
       "study.toml:19: axes.sheet.layers = [1, 0]: case layers0: case layers0:10: sheet.layers = "
       "0: must be"},
      {study("models = [\"coarse\", \"fvk2\"]\n"),
       "study.toml:3: models = [ 'coarse', 'fvk2' ]: unknown model \"fvk2\" (known: coarse, "
       "coarse-lammps, A, B, scalar, properties)"},
      {study(models, "[[comparison]]\nname = \"x\"\nmodels = [\"coarse\", \"A\"]\n"),
       "no case runs both coarse and A"},
      {study(models,
             "[[comparison]]\nname = \"x\"\nmodel = \"coarse\"\nacross = \"sheet.layers\"\nvalues "
             "= [1, 2]\n"),
       "across = \"sheet.layers\": no case has this axis"},
      {study(models + "[run]\ncoarse_integrator = \"rk4\"\n"),
       "study.toml:5: run.coarse_integrator = \"rk4\""},
      {study(models,
             "[axes]\nsheet.layers = [1, 2]\n[[comparison]]\nname = \"x\"\nmodel = "
             "\"coarse\"\nacross = \"sheet.layers\"\nvalues = [1, 2]\nrequired = false\n"),
       "a comparison that is not required says why"},
      {study(models,
             "[axes]\nsheet.layers = [1, 2]\n[[comparison]]\nname = \"x\"\nmodel = "
             "\"coarse\"\nacross = \"sheet.layers\"\nvalues = [1, "
             "2]\n[comparison.tolerances]\n\"height.rmse\" = 1.0\n"),
       "study.toml:26: comparison[0].tolerances.height.rmse = 1: not a delam compare tolerance"},
      {"schema = 2\nname = \"s\"\n", "study.toml:1: schema = 2: unsupported study schema"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find(c.expect), std::string::npos)
        << "expected \"" << c.expect << "\" in \"" << e << "\"";
  }
}

TEST(StudyFile, ShippedStudiesAreValid) {
  for (const char* name :
       {"smoke-validation", "atomistic-bc-smoke", "atomistic-bc-medium", "atomistic-bc-paper",
        "four-particles-smoke", "four-particles-medium", "four-particles-paper",
        "nuclei-pairs-smoke", "nuclei-pairs-medium", "nuclei-pairs-paper", "random-field-smoke",
        "random-field-medium", "random-field-paper", "model-B-smoke", "model-B-medium",
        "model-B-paper", "scalar-vs-cg-smoke", "scalar-vs-cg-medium", "scalar-vs-cg-paper",
        "single-wrinkle-paper"}) {
    SCOPED_TRACE(name);
    const auto file = std::filesystem::path(DELAM_SOURCE_DIR) / "inputs" / "studies" /
                      (std::string(name) + ".toml");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    const auto st = delam::study::read_study(file);
    EXPECT_FALSE(st.cases.empty());
    if (std::string(name).find("paper") != std::string::npos) {
      EXPECT_TRUE(st.cluster_sized);
    }
  }
}

}  // namespace
