// The model registry (delam/scenario/models.hpp): every entry's names round-trip, aliases read,
// unknown names are refused, the flags agree with what the model libraries do, and the cost
// estimate is the documented product (particles or atoms x step cap / rate).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "delam/scenario/lattice.hpp"
#include "delam/scenario/models.hpp"
#include "delam/scenario/scenario.hpp"

namespace {
using namespace delam::scenario;

TEST(ModelRegistry, EveryStudyNameAndRunIdRoundTrips) {
  // The table as the study files, run.json and docs/adding-a-model.md name it: a wrong or
  // missing entry fails here.
  const std::pair<const char*, const char*> expected[] = {
      {"coarse", "coarse"}, {"coarse-lammps", "coarse-lammps"},
      {"A", "atomistic-A"}, {"B", "atomistic-B"},
      {"scalar", "scalar"}, {"properties", ""}};
  ASSERT_EQ(models().size(), std::size(expected));
  std::size_t i = 0;
  for (const ModelInfo& m : models()) {
    EXPECT_EQ(m.study_name, expected[i].first);
    EXPECT_EQ(m.run_id, expected[i].second);
    EXPECT_EQ(model_by_study_name(m.study_name), &m) << m.study_name;
    if (!m.run_id.empty()) {
      EXPECT_EQ(model_by_run_id(m.run_id), &m) << m.run_id;
    }
    ++i;
  }
  EXPECT_EQ(study_model_names(), "coarse, coarse-lammps, A, B, scalar, properties");
  EXPECT_EQ(run_model_ids(), "coarse, coarse-lammps, atomistic-A, atomistic-B, scalar");
}

TEST(ModelRegistry, NamesAreUniqueAcrossStudyNamesRunIdsAndAliases) {
  std::set<std::string> study, run;
  for (const ModelInfo& m : models()) {
    EXPECT_TRUE(study.insert(std::string(m.study_name)).second) << m.study_name;
    if (!m.run_id.empty()) {
      EXPECT_TRUE(run.insert(std::string(m.run_id)).second) << m.run_id;
    }
    if (!m.alias.empty()) {
      EXPECT_TRUE(run.insert(std::string(m.alias)).second) << m.alias;
    }
  }
}

TEST(ModelRegistry, AliasesReadAsTheirRunId) {
  // run.json says "atomistic-A"; a study says "A": the loader reads both as one model.
  ASSERT_NE(model_by_run_id("A"), nullptr);
  EXPECT_EQ(model_by_run_id("A")->run_id, "atomistic-A");
  EXPECT_EQ(model_by_run_id("A"), model_by_study_name("A"));
  ASSERT_NE(model_by_run_id("B"), nullptr);
  EXPECT_EQ(model_by_run_id("B")->run_id, "atomistic-B");
}

TEST(ModelRegistry, UnknownNamesAreRefused) {
  EXPECT_EQ(model_by_study_name("C"), nullptr);
  EXPECT_EQ(model_by_study_name("atomistic-A"), nullptr);  // a run id, not a study name
  EXPECT_EQ(model_by_run_id("atomistic-C"), nullptr);
  EXPECT_EQ(model_by_run_id("properties"), nullptr);  // writes no run directory
  EXPECT_EQ(model_by_run_id(""), nullptr);
  EXPECT_EQ(model_by_study_name(""), nullptr);
}

TEST(ModelRegistry, AtomisticEntriesNameTheScenariosModelAndItsRunId) {
  // The atomistic library writes run.json "atomistic-" + to_string(model) (atomistic/src):
  // the registry's run_id of the entry with that letter must be the same string.
  for (const AtomisticModel a : {AtomisticModel::lj_wall, AtomisticModel::silicon}) {
    const ModelInfo* m = model_by_study_name(to_string(a));
    ASSERT_NE(m, nullptr) << to_string(a);
    EXPECT_EQ(m->atomistic_letter, to_string(a));
    EXPECT_EQ(m->run_id, std::string("atomistic-") + to_string(a));
    EXPECT_EQ(m->sheet, ModelSheet::atomistic);
  }
  for (const ModelInfo& m : models())
    EXPECT_EQ(m.atomistic_letter.empty(), m.sheet != ModelSheet::atomistic) << m.study_name;
}

TEST(ModelRegistry, FlagsAgreeWithHowEachModelRuns) {
  for (const ModelInfo& m : models()) {
    // MPI is how LAMMPS runs on ranks: no model runs under MPI without LAMMPS.
    if (m.uses_mpi) {
      EXPECT_TRUE(m.uses_lammps) << m.study_name;
    }
    // Only delam's own run commands continue a staging directory (--resume).
    if (m.resumes) {
      EXPECT_FALSE(m.uses_lammps) << m.study_name;
    }
    EXPECT_EQ(m.sheet == ModelSheet::none, m.run_id.empty()) << m.study_name;
    EXPECT_EQ(m.cost == CostBasis::none, m.rate_per_s == 0) << m.study_name;
    if (m.rate_per_s > 0) {
      EXPECT_FALSE(m.rate_source.empty()) << m.study_name;
    }
    EXPECT_FALSE(m.description.empty()) << m.study_name;
    EXPECT_FALSE(m.outputs.empty()) << m.study_name;
  }
  EXPECT_TRUE(model_by_study_name("coarse")->resumes);
  EXPECT_TRUE(model_by_study_name("scalar")->resumes);
  EXPECT_TRUE(model_by_study_name("coarse")->uses_threads);
  EXPECT_FALSE(model_by_study_name("coarse-lammps")->resumes);
  EXPECT_FALSE(model_by_study_name("scalar")->in_properties);
  EXPECT_TRUE(model_by_study_name("B")->in_properties);
}

TEST(ModelRegistry, CostIsSheetSizeTimesStepCapOverRate) {
  const Scenario s = parse_scenario(R"(
schema = 1
name = "cost"
[sheet]
size_nm = [10.0, 8.0]
[[particles]]
center_nm = [0.0, 0.0]
diameter_nm = 1.0
[coarse]
max_steps = 30000
edge_band_nm = 1.5
[scalar]
max_iterations = 40
[atomistic.protocol]
contact_max_steps = 1000
relax_max_steps = 3000
)",
                                    "cost");
  const ModelInfo& coarse = *model_by_study_name("coarse");
  const double particles = coarse_lattice(s).count();
  ASSERT_GT(particles, 100);
  EXPECT_DOUBLE_EQ(model_work(coarse, s), particles * 30000);
  EXPECT_DOUBLE_EQ(model_seconds_estimate(coarse, s, 2),
                   particles * 30000 / (coarse.rate_per_s * 2));
  const ModelInfo& scalar = *model_by_study_name("scalar");
  EXPECT_DOUBLE_EQ(model_work(scalar, s), scalar_lattice(s).count() * 40.0);
  // 100 x 80 A of graphene at 2.6193 A^2 per atom: 3054.2 atoms, x 4000 steps.
  const ModelInfo& a = *model_by_study_name("A");
  EXPECT_NEAR(model_work(a, s), 8000.0 / 2.6193 * 4000, 1e-6);
  EXPECT_NEAR(model_seconds_estimate(a, s, 1), 8000.0 / 2.6193 * 4000 / 1.2e5, 1e-9);
  EXPECT_EQ(model_seconds_estimate(*model_by_study_name("properties"), s, 1), 0);
}

}  // namespace
