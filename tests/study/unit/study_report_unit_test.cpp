// Study models "scalar" and "properties" (plan, material sharing) and the report's nucleus-pair
// figure and material-property table, on a planned study directory (`run_study --plan-only`)
// filled with small synthetic `delam measure` / `delam properties` outputs: no model runs.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "delam/common/error.hpp"
#include "delam/study/manifest.hpp"
#include "delam/study/report.hpp"
#include "delam/study/runner.hpp"
#include "delam/study/study.hpp"
#include "support.hpp"

namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;
using delam::study::parse_study;

/// Two antiparallel nuclei along x with tips (-gx/2, -gy/2) and (gx/2, gy/2): the tip offset
/// along the nuclei is gx (the paper's Y), across them gy (the paper's X).
std::string nuclei_value(double gx, double gy) {
  return fmt::format(
      "[{{ from_nm = [-20.0, {1}], to_nm = [{0}, {1}], width_nm = 1.0, force = 0.01 }}, "
      "{{ from_nm = [20.0, {2}], to_nm = [{3}, {2}], width_nm = 1.0, force = 0.01 }}]",
      -gx / 2, -gy / 2, gy / 2, gx / 2);
}

const std::string kNucleiStudy =
    "schema = 1\nname = \"np\"\nmodels = [\"coarse\", \"properties\"]\n"
    "[scenario]\nschema = 1\nname = \"np\"\n"
    "[scenario.sheet]\nsize_nm = [50.0, 50.0]\n"
    "[axes.nuclei]\nlabels = [\"a\", \"b\", \"c\", \"d\"]\nvalues = [\n  " +
    nuclei_value(10, 10) + ",\n  " + nuclei_value(20, 10) + ",\n  " + nuclei_value(10, 20) +
    ",\n  " + nuclei_value(20, 20) + "]\n";

delam::study::RunOptions plan_only() {
  delam::study::RunOptions o;
  o.plan_only = true;
  o.quiet = true;
  o.delam = "delam";
  return o;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

const json& steps_of(const json& manifest, const std::string& case_name) {
  for (const json& c : manifest["cases"])
    if (c["name"] == case_name) return c["steps"];
  throw std::runtime_error("no case " + case_name);
}

TEST(StudyModels, ScalarRunsAndIsMeasuredAndCompared) {
  const auto st = parse_study(
      "schema = 1\nname = \"s\"\nmodels = [\"coarse\", \"scalar\"]\nscenario = \"" +
          (fs::path(DELAM_SOURCE_DIR) / "inputs" / "scalar-smoke.toml").string() +
          "\"\n[[comparison]]\nname = \"scalar-vs-cg\"\nmodels = [\"coarse\", \"scalar\"]\n",
      "study.toml", ".");
  ASSERT_EQ(st.cases.size(), 1u);
  ASSERT_EQ(st.comparisons.size(), 1u);
  delam::test::TempDir tmp("study-scalar");
  std::ostringstream log;
  delam::study::run_study(st, tmp / "s", plan_only(), log);
  const json m = read_json(tmp / "s" / "manifest.json");
  std::vector<std::string> ids;
  for (const json& s : steps_of(m, "s")) ids.push_back(s["id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"s/coarse/run", "s/coarse/measure", "s/scalar/run",
                                           "s/scalar/measure"}));
  const json& run = steps_of(m, "s")[2];
  EXPECT_EQ(run["command"], json({"delam", "scalar", "run", "cases/s/scenario.toml", "-o",
                                  "cases/s/scalar", "-q"}));
  EXPECT_EQ(m["comparisons"][0]["step"]["command"][3], "cases/s/scalar");
}

TEST(StudyModels, PropertiesRunOncePerMaterial) {
  // Boundary and spacing do not change the material: one properties run for the four cases;
  // the layer count does: a second run.
  const std::string base =
      "schema = 1\nname = \"p\"\nmodels = [\"coarse\", \"properties\"]\n"
      "[scenario]\nschema = 1\nname = \"p\"\n[scenario.sheet]\nsize_nm = [20.0, 20.0]\n"
      "[[scenario.particles]]\ncenter_nm = [-3.0, 0.0]\ndiameter_nm = 2.0\n"
      "[[scenario.particles]]\ncenter_nm = [3.0, 0.0]\ndiameter_nm = 2.0\n"
      "[axes]\nsheet.boundary = [\"open\", \"periodic\"]\n"
      "\"particles[1].center_nm\" = { values = [[3.0, 0.0], [6.0, 0.0]], labels = [\"s6\", "
      "\"s9\"] }\n";
  const auto one = parse_study(base, "study.toml", ".");
  ASSERT_EQ(one.cases.size(), 4u);
  EXPECT_TRUE(one.cases[0].properties_run_by.empty());
  for (std::size_t i = 1; i < 4; ++i) EXPECT_EQ(one.cases[i].properties_run_by, "open-s6");
  EXPECT_EQ(one.cases[0].properties_models, (std::vector<std::string>{"coarse"}));

  const auto two = parse_study(base + "sheet.layers = [1, 2]\n", "study.toml", ".");
  ASSERT_EQ(two.cases.size(), 8u);
  int owners = 0;
  for (const auto& c : two.cases) owners += c.properties_run_by.empty();
  EXPECT_EQ(owners, 2);

  delam::test::TempDir tmp("study-properties");
  std::ostringstream log;
  delam::study::run_study(two, tmp / "p", plan_only(), log);
  const json m = read_json(tmp / "p" / "manifest.json");
  int property_steps = 0;
  for (const json& c : m["cases"]) {
    ASSERT_TRUE(c["properties"].is_object()) << c["name"];
    EXPECT_EQ(c["properties"]["output"],
              "cases/" + c["properties"]["run_by"].get<std::string>() + "/properties");
    for (const json& s : c["steps"])
      if (s["kind"] == "properties") {
        ++property_steps;
        EXPECT_EQ(s["command"], json({"delam", "properties",
                                      "cases/" + c["name"].get<std::string>() + "/scenario.toml",
                                      "-o", "cases/" + c["name"].get<std::string>() + "/properties",
                                      "--models", "coarse", "--lmp", "lmp", "-q"}));
      }
    // properties is not a run: nothing to measure.
    for (const json& s : c["steps"])
      EXPECT_NE(s["id"], c["name"].get<std::string>() + "/properties/measure");
  }
  EXPECT_EQ(property_steps, 2);
}

TEST(StudyModels, PropertiesSettingsAndRefusals) {
  const std::string head = "schema = 1\nname = \"p\"\n";
  const std::string rest =
      "[scenario]\nschema = 1\nname = \"p\"\n[scenario.sheet]\nsize_nm = [20.0, 20.0]\n";
  const auto st = parse_study(
      head + "models = [\"coarse\", \"A\", \"properties\"]\n[properties]\nmodels = [\"coarse\"]\n" +
          rest,
      "study.toml", ".");
  EXPECT_EQ(st.cases[0].properties_models, (std::vector<std::string>{"coarse"}));
  // Without [properties]: the case's own models that delam properties measures.
  EXPECT_EQ(
      parse_study(head + "models = [\"coarse\", \"A\", \"properties\"]\n" + rest, "study.toml", ".")
          .cases[0]
          .properties_models,
      (std::vector<std::string>{"coarse", "A"}));
  auto error_of = [](const std::string& text) -> std::string {
    try {
      (void)parse_study(text, "study.toml", ".");
    } catch (const delam::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of(head + "models = [\"scalar\", \"properties\"]\n" + rest)
                .find("the case runs no model that delam properties measures"),
            std::string::npos);
  EXPECT_NE(error_of(head +
                     "models = [\"coarse\", \"properties\"]\n[properties]\nmodels = "
                     "[\"scalar\"]\n" +
                     rest)
                .find("study.toml:5: properties.models"),
            std::string::npos);
  EXPECT_NE(error_of(head +
                     "models = [\"coarse\", \"properties\"]\n[properties]\nmodel = "
                     "[\"coarse\"]\n" +
                     rest)
                .find("study.toml:5: properties.model = [\"coarse\"]: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(head + "models = [\"coarse\", \"properties\"]\n" + rest +
                     "[[comparison]]\nname = \"x\"\nmodels = [\"properties\", \"coarse\"]\n")
                .find("writes a property table, not a run"),
            std::string::npos);
}

/// metrics.json of `delam measure` with only what the study figures read.
json metrics(double xi0, double xi1, double mu0, double nu0, bool joined) {
  return {{"format", "delam-metrics"},
          {"center_height_A", 1.0},
          {"ridges_per_particle", json::array()},
          {"nuclei",
           {{{"mu_nm", mu0}, {"nu_nm", nu0}, {"xi_nm", xi0}},
            {{"mu_nm", mu0 * xi1 / xi0}, {"nu_nm", nu0 * xi1 / xi0}, {"xi_nm", xi1}}}},
          {"nuclei_joined", joined}};
}

TEST(StudyReport, NucleusPairFigureAndPropertyTable) {
  const auto st = parse_study(kNucleiStudy, "study.toml", ".");
  ASSERT_EQ(st.cases.size(), 4u);
  delam::test::TempDir tmp("study-report");
  const fs::path dir = tmp / "np";
  std::ostringstream log;
  delam::study::run_study(st, dir, plan_only(), log);
  // Synthetic measure outputs: case d's sheet is not attached (nuclei null), it is left out.
  const std::vector<std::pair<std::string, json>> measured = {
      {"a", metrics(8.0, 8.4, 7.0, 3.0, true)},
      {"b", metrics(12.0, 12.0, 10.0, 4.0, false)},
      {"c", metrics(9.0, 9.6, 8.0, 2.5, false)},
  };
  for (const auto& [name, mj] : measured) {
    fs::create_directories(dir / "cases" / name / "measure-coarse");
    delam::test::write_text(dir / "cases" / name / "measure-coarse" / "metrics.json", mj.dump());
  }
  json detached = metrics(1, 1, 1, 1, false);
  detached["nuclei"] = nullptr;
  fs::create_directories(dir / "cases" / "d" / "measure-coarse");
  delam::test::write_text(dir / "cases" / "d" / "measure-coarse" / "metrics.json", detached.dump());
  // properties.json of `delam properties --models coarse` (the paper's CG: closed forms).
  const double ks = 20.0, e2d = 4 * ks / std::sqrt(3.0);
  const json props = {
      {"format", "delam-properties"},
      {"version", 1},
      {"models",
       {{"coarse",
         {{"wall_seconds", 2.5},
          {"elastic",
           {{"C11_N_per_m", 832.52},
            {"C22_N_per_m", 832.52},
            {"C12_N_per_m", 277.51},
            {"E2D_N_per_m", e2d * 16.0218},
            {"E2D_eV_per_A2", e2d},
            {"poisson_xy", 1.0 / 3}}},
          {"bending", {{"kappa_eV", 1.7320}, {"small_radius_deviation_relative", 0.0058}}},
          {"adhesion",
           {{"work_of_adhesion_J_per_m2", nullptr},
            {"equilibrium_height_A", 0.9995},
            {"height_for_model_A_work_A", 342.7}}},
          {"derived",
           {{"particle_radius_A", 0.0},
            {"delaminated_radius_A", nullptr},
            {"elastocapillary_length_A", nullptr}}}}}}}};
  fs::create_directories(dir / "cases" / "a" / "properties");
  delam::test::write_text(dir / "cases" / "a" / "properties" / "properties.json", props.dump());

  const auto r = delam::study::write_report(dir, {}, log);
  const std::string html = delam::test::read_text(r.index);
  const fs::path png = dir / "report" / "img" / "study-nucleus-pairs-coarse.png";
  ASSERT_TRUE(fs::exists(png)) << log.str();
  EXPECT_GT(fs::file_size(png), 20000u);  // three panels with data, not an empty canvas
  EXPECT_NE(html.find("img/study-nucleus-pairs-coarse.png"), std::string::npos);
  EXPECT_NE(html.find("nucleus pairs as in the paper&#39;s Fig. 2 (3 cases)"), std::string::npos);
  // The property table: one run (cases a-d share it), values with units, n/a where undefined.
  EXPECT_NE(html.find("<h2 id=\"properties\">Material properties</h2>"), std::string::npos);
  EXPECT_NE(html.find("<h3>cases/a/properties</h3><p>cases: a, b, c, d</p>"), std::string::npos);
  EXPECT_NE(html.find("<td>E2D (eV/&Aring;<sup>2</sup>)</td><td>46.188</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>Poisson ratio &nu;<sub>xy</sub></td><td>0.33333</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>bending rigidity &kappa; (eV)</td><td>1.732</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>work of adhesion &Gamma; (J/m<sup>2</sup>)</td><td>n/a</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>C11 / C22 / C12 (N/m)</td><td>832.52 / 832.52 / 277.51</td>"),
            std::string::npos);
  // The literature reference values beside the model (issue 26): the CG's E2D 740 N/m is far
  // (x2.18) from Lee et al.'s 340 N/m and marked red; kappa 1.732 eV is outside 1.2-1.5 eV.
  EXPECT_NE(html.find("<td>E2D (N/m)</td><td>340 (290-390) N/m</td><td>Lee, Wei, Kysar, Hone, "
                      "Science 321, 385 (2008)"),
            std::string::npos);
  EXPECT_NE(html.find("<td class=\"fail\">far (x2.18)</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>outside (x1.24)</td>"), std::string::npos);
  EXPECT_NE(html.find("Nat. Nanotech. 6, 543 (2011)"), std::string::npos);
  // Each case points to the shared table instead of a "not measured" line.
  EXPECT_NE(html.find("b / properties: see <a href=\"#properties\">"), std::string::npos);
  EXPECT_EQ(html.find("b / properties: not measured"), std::string::npos);

  // No wrinkle grew anywhere (nuclei.csv grown = 0, mu = nu = xi = 0): no figure of zeros, a
  // note saying why.
  for (const char* name : {"a", "b", "c"}) {
    const fs::path md = dir / "cases" / name / "measure-coarse";
    delam::test::write_text(md / "metrics.json", metrics(0, 0, 0, 0, false).dump());
    delam::test::write_text(md / "nuclei.csv",
                            "run,nucleus,grown,mu_nm,nu_nm,nu_signed_nm,xi_nm,mu_over_nu,base_x_nm,"
                            "base_y_nm,tip_x_nm,tip_y_nm,joined\ncoarse,0,0,0,0,0,0,,-5,-5,-5,-5,"
                            "0\ncoarse,1,0,0,0,0,0,,5,5,5,5,0\n");
  }
  const std::string none = delam::test::read_text(delam::study::write_report(dir, {}, log).index);
  EXPECT_EQ(none.find("study-nucleus-pairs-coarse.png"), std::string::npos);
  EXPECT_NE(none.find("in none of the 3 measured cases did a wrinkle grow beyond its nucleus"),
            std::string::npos);

  // A missing properties.json is reported in red, not silently dropped.
  fs::remove(dir / "cases" / "a" / "properties" / "properties.json");
  const std::string again = delam::test::read_text(delam::study::write_report(dir, {}, log).index);
  EXPECT_NE(again.find("class=\"fail\">no properties table: cases/a/properties/properties.json"),
            std::string::npos);
}

}  // namespace
