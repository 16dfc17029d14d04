// Literature reference values (issue 26): the registry carries the cited values, the n-layer
// scaling is the paper's, and the "far" flag is computed from the model / reference ratio.
#include "delam/properties/reference_values.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "delam/properties/properties.hpp"

namespace delam::properties {
namespace {

using nlohmann::json;

const ReferenceValue& ref(const std::string& key) {
  for (const auto& r : reference_values())
    if (r.key == key) return r;
  throw std::runtime_error("no reference " + key);
}

// The numbers measured in docs/validation/properties.md (paper CG, AIREBO on models A and B).
json measured(int layers) {
  return {{"format", "delam-properties"},
          {"version", 1},
          {"sheet_layers", layers},
          {"models",
           {{"coarse",
             {{"elastic", {{"E2D_N_per_m", 740.01}}},
              {"bending", {{"kappa_eV", 1.7320}}},
              {"adhesion", {{"work_of_adhesion_J_per_m2", nullptr}}}}},
            {"A",
             {{"elastic", {{"E2D_N_per_m", 278.74}}},
              {"bending", {{"kappa_eV", 0.9681}}},
              {"adhesion", {{"work_of_adhesion_J_per_m2", 0.25288}}}}},
            {"B", {{"adhesion", {{"work_of_adhesion_J_per_m2", 3.5044}}}}}}}};
}

TEST(ReferenceValues, TableCarriesTheCitedGrapheneValues) {
  ASSERT_EQ(reference_values().size(), 3u);
  const auto& e = ref("E2D_N_per_m");
  EXPECT_EQ(e.section, "elastic");
  EXPECT_DOUBLE_EQ(e.value, 340);
  EXPECT_DOUBLE_EQ(e.low, 290);
  EXPECT_DOUBLE_EQ(e.high, 390);
  EXPECT_NE(e.citation.find("Science 321, 385 (2008)"), std::string_view::npos);
  const auto& k = ref("kappa_eV");
  EXPECT_EQ(k.section, "bending");
  EXPECT_DOUBLE_EQ(k.low, 1.2);
  EXPECT_DOUBLE_EQ(k.high, 1.5);
  EXPECT_NE(k.citation.find("Fasolino"), std::string_view::npos);
  const auto& g = ref("work_of_adhesion_J_per_m2");
  EXPECT_EQ(g.section, "adhesion");
  EXPECT_DOUBLE_EQ(g.value, 0.45);
  EXPECT_NE(g.citation.find("Nat. Nanotech. 6, 543 (2011)"), std::string_view::npos);
}

TEST(ReferenceValues, LayerScalingIsThePapersAndKoenigsMultilayerValue) {
  EXPECT_DOUBLE_EQ(reference_for(ref("E2D_N_per_m"), 5).value, 1700);
  EXPECT_DOUBLE_EQ(reference_for(ref("kappa_eV"), 2).high, 12);
  EXPECT_DOUBLE_EQ(reference_for(ref("work_of_adhesion_J_per_m2"), 1).value, 0.45);
  EXPECT_DOUBLE_EQ(reference_for(ref("work_of_adhesion_J_per_m2"), 3).value, 0.31);
  EXPECT_NE(reference_for(ref("work_of_adhesion_J_per_m2"), 10).note.find("not measured"),
            std::string::npos);
}

TEST(ReferenceValues, FarFlagIsComputedFromTheRatio) {
  const auto& e = ref("E2D_N_per_m");
  const json within = 350.0, edge = 680.0, beyond = 681.0, low = 169.0;
  auto c = compare_to_reference(e, 1, "m", &within);
  EXPECT_TRUE(c.within);
  EXPECT_FALSE(c.far);
  EXPECT_EQ(c.verdict, "within");
  EXPECT_FALSE(compare_to_reference(e, 1, "m", &edge).far);  // ratio exactly kFarFactor
  EXPECT_TRUE(compare_to_reference(e, 1, "m", &beyond).far);
  EXPECT_TRUE(compare_to_reference(e, 1, "m", &low).far);  // 0.497 < 1/2
  const json null = nullptr;
  c = compare_to_reference(e, 1, "m", &null);
  EXPECT_FALSE(c.measured);
  EXPECT_FALSE(c.far);
  EXPECT_EQ(c.verdict, "n/a");
  EXPECT_EQ(compare_to_reference(e, 1, "m", nullptr).verdict, "not measured");
}

TEST(ReferenceValues, MeasuredModelsAgainstTheLiterature) {
  const auto rows = reference_rows(measured(1));
  ASSERT_EQ(rows.size(), 3u);
  auto find = [&](const std::string& key, const std::string& model) {
    for (const auto& r : rows)
      if (r.reference->key == key)
        for (const auto& c : r.models)
          if (c.model == model) return c;
    throw std::runtime_error(key + " " + model);
  };
  const auto cg_e = find("E2D_N_per_m", "coarse");
  EXPECT_TRUE(cg_e.far);
  EXPECT_NEAR(cg_e.ratio, 740.01 / 340, 1e-12);
  EXPECT_EQ(cg_e.verdict, "far (x2.18)");
  const auto a_e = find("E2D_N_per_m", "A");
  EXPECT_FALSE(a_e.far);
  EXPECT_FALSE(a_e.within);  // 278.74 < 290
  EXPECT_EQ(a_e.verdict, "outside (x0.82)");
  const auto b_g = find("work_of_adhesion_J_per_m2", "B");
  EXPECT_TRUE(b_g.far);
  EXPECT_EQ(b_g.verdict, "far (x7.79)");
  EXPECT_FALSE(find("work_of_adhesion_J_per_m2", "A").far);  // x0.56
  EXPECT_EQ(find("work_of_adhesion_J_per_m2", "coarse").verdict, "n/a");
  EXPECT_EQ(find("kappa_eV", "B").verdict, "not measured");
  // five layers: the CG's kappa n^3 1.732 = 216.5 eV against 175 (150-187.5) eV: outside
  json five = measured(5);
  five["models"]["coarse"]["bending"]["kappa_eV"] = 125 * 1.7320;
  for (const auto& r : reference_rows(five))
    if (r.reference->key == "kappa_eV") {
      EXPECT_DOUBLE_EQ(r.scaled.value, 175);
      EXPECT_EQ(r.models.front().verdict, "outside (x1.24)");
    }
}

TEST(ReferenceValues, PropertiesTableTextCarriesTheReferenceBlock) {
  const std::string t = format_table(measured(1));
  EXPECT_NE(t.find("literature reference values"), std::string::npos);
  EXPECT_NE(t.find("far (x7.79)"), std::string::npos);
  EXPECT_NE(t.find("Koenig"), std::string::npos);
}

}  // namespace
}  // namespace delam::properties
