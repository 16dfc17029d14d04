// The study's part of the model registry (study/src/model_steps.cpp): one entry per
// scenario::kModels entry, and the steps each model makes of a case.
#include <gtest/gtest.h>

#include <string>

#include "delam/common/error.hpp"
#include "delam/scenario/models.hpp"
#include "delam/study/study.hpp"
#include "model_steps.hpp"

namespace {
using namespace delam;
using namespace delam::study;

TEST(StudyModels, OneEntryPerRegistryModelInItsOrder) {
  ASSERT_EQ(study_models().size(), scenario::models().size());
  for (std::size_t i = 0; i < study_models().size(); ++i) {
    EXPECT_EQ(study_models()[i].study_name, scenario::models()[i].study_name);
    EXPECT_EQ(&study_model(scenario::models()[i].study_name), &study_models()[i]);
  }
  try {
    (void)study_model("C");
    FAIL() << "model C has steps";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "model C: the study runner has no steps for it");
  }
}

const Study& all_models_study() {
  static const Study st = parse_study(R"(schema = 1
name = "s"
models = ["coarse", "coarse-lammps", "A", "B", "scalar", "properties"]
[scenario]
schema = 1
name = "base"
[scenario.sheet]
size_nm = [10.0, 10.0]
[[scenario.particles]]
center_nm = [0.0, 0.0]
diameter_nm = 1.0
[scenario.coarse]
edge_band_nm = 1.5
)",
                                      "study.toml", ".");
  return st;
}

/// The steps of `model` for the study's one case with --np 2 --threads 3.
std::vector<Step> steps_of(const std::string& model) {
  const Study& st = all_models_study();
  RunOptions o;
  o.np = 2;
  o.threads = 3;
  const Case& c = st.cases.at(0);
  const auto step = [&](const std::string& kind) {
    Step s;
    s.kind = kind;
    s.model = model;
    return s;
  };
  const StepContext x{st,  c, o, "delam", "cases/c/scenario.toml", "cases/c", "cases/c/" + model,
                      step};
  return study_model(model).steps(x);
}

std::vector<std::string> kinds(const std::vector<Step>& steps) {
  std::vector<std::string> k;
  for (const Step& s : steps) k.push_back(s.kind);
  return k;
}

TEST(StudyModels, EachModelsStepsAndWhatTheyRun) {
  auto s = steps_of("coarse");
  ASSERT_EQ(kinds(s), (std::vector<std::string>{"run"}));
  EXPECT_EQ(s[0].argv, (std::vector<std::string>{"delam", "coarse", "run", "cases/c/scenario.toml",
                                                 "-o", "cases/c/coarse", "--integrator", "damped",
                                                 "--threads", "3"}));
  EXPECT_EQ(s[0].cores, 3);

  s = steps_of("coarse-lammps");
  ASSERT_EQ(kinds(s), (std::vector<std::string>{"export", "lammps"}));
  EXPECT_EQ(s[1].argv,
            (std::vector<std::string>{"mpirun", "-np", "2", "lmp", "-in", "in.coarse.lmp", "-log",
                                      "log.lammps", "-nocite"}));
  EXPECT_EQ(s[1].cwd, "cases/c/coarse-lammps");
  EXPECT_EQ(s[1].cores, 2);

  for (const char* m : {"A", "B"}) {
    s = steps_of(m);
    ASSERT_EQ(kinds(s), (std::vector<std::string>{"generate", "run"})) << m;
    EXPECT_EQ(s[1].argv[1], "atomistic");
    EXPECT_EQ(s[1].cores, 2);
    EXPECT_EQ(s[1].hashed.size(), std::string(m) == "B" ? 2u : 1u) << m;
  }

  s = steps_of("scalar");
  ASSERT_EQ(kinds(s), (std::vector<std::string>{"run"}));
  EXPECT_EQ(s[0].argv, (std::vector<std::string>{"delam", "scalar", "run", "cases/c/scenario.toml",
                                                 "-o", "cases/c/scalar", "-q"}));

  s = steps_of("properties");
  ASSERT_EQ(kinds(s), (std::vector<std::string>{"properties"}));
  EXPECT_EQ(s[0].argv.at(6), "coarse,coarse-lammps,A,B");  // --models: the registry's in_properties
}

TEST(StudyModels, ResumingModelsEndInADelamRunCommand) {
  // The executor adds --resume to a model's "run" step when the registry says it resumes: that
  // step must be `delam <model> run`, which has the option.
  for (const scenario::ModelInfo& m : scenario::models()) {
    const std::vector<Step> s = steps_of(std::string(m.study_name));
    ASSERT_FALSE(s.empty()) << m.study_name;
    if (!m.resumes) continue;
    EXPECT_EQ(s.back().kind, "run") << m.study_name;
    EXPECT_EQ(s.back().argv.at(2), "run") << m.study_name;
    EXPECT_EQ(s.back().argv.at(0), "delam") << m.study_name;
  }
}

}  // namespace
