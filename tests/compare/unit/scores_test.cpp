// Scores, tolerances and the verdict.
#include "delam/compare/scores.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"
#include "delam/common/error.hpp"
#include "delam/compare/metric_table.hpp"
#include "support.hpp"

namespace delam::test {
namespace {

compare::RunMeasurement measured(const std::string& label, const scenario::Scenario& s,
                                 const HeightFn& f) {
  const compare::SheetState sh = coarse_sheet(s, f);
  const auto m = measure(sh, s);
  compare::RunMeasurement r;
  r.label = label;
  r.field = m.field;
  r.wrinkles = m.wrinkles;
  r.edges = compare::measure_edges(sh, s);
  for (const auto& l : compare::default_profile_lines(s, m.field.grid))
    r.profiles.push_back(compare::sample_profile(m.field, l, 2.5));
  return r;
}

const scenario::Scenario& pair_scenario() {
  static const scenario::Scenario s = scenario::parse_scenario(
      scenario_text("pair", 40, 40, false, particle_table(-7.5, 0, 4) + particle_table(7.5, 0, 4)),
      "t");
  return s;
}

double pair_field(double x, double y) {
  return std::max({tent(x, y, -75, 0, 20, 12), tent(x, y, 75, 0, 20, 12),
                   gaussian_ridge(-75, 0, 75, 0, 9, 10)(x, y)});
}

TEST(Scores, IdenticalRunsPassWithZeroDifference) {
  const auto& s = pair_scenario();
  const auto a = measured("a", s, pair_field), b = measured("b", s, pair_field);
  const compare::PairScores p = compare::score_pair(a, b, compare::default_tolerances());
  EXPECT_TRUE(p.pass);
  EXPECT_TRUE(p.failures.empty());
  EXPECT_EQ(p.field.rmse_A, 0);
  EXPECT_EQ(p.field.max_abs_dh_A, 0);
  EXPECT_NEAR(p.field.pearson_r, 1, 1e-12);
  EXPECT_NEAR(p.field.common_fraction, 1, 1e-12);
  ASSERT_EQ(p.profiles.size(), 2u);
  EXPECT_EQ(p.profiles[0].rmse_A, 0);
  EXPECT_GT(p.profiles[0].samples, 100u);
}

TEST(Scores, AnOffsetAndAMissingRidgeFailWithTheirNames) {
  const auto& s = pair_scenario();
  const auto a = measured("cg", s, pair_field);
  // The other run: 1.5 A higher everywhere except its flat part, and no ridge between the
  // particles.
  auto other = [](double x, double y) {
    return 1.5 * std::exp(-(x * x + y * y) / 20000.0) +
           std::max(tent(x, y, -75, 0, 20, 12), tent(x, y, 75, 0, 20, 12));
  };
  const auto b = measured("atomistic", s, other);
  const compare::PairScores p = compare::score_pair(a, b, compare::default_tolerances());
  EXPECT_FALSE(p.pass);
  auto find = [&](const std::string& name) -> const compare::Check& {
    for (const auto& c : p.checks)
      if (c.name == name) return c;
    throw std::runtime_error("no check " + name);
  };
  EXPECT_FALSE(find("metrics.joined_particle_pairs").pass);
  EXPECT_EQ(find("metrics.joined_particle_pairs").value, 1);
  EXPECT_NE(find("metrics.joined_particle_pairs").note.find("(0,1)"), std::string::npos);
  EXPECT_EQ(find("metrics.ridges_per_particle").value, 1)
      << "one ridge per particle in one run, none in the other";
  EXPECT_TRUE(find("metrics.ridges_per_particle").pass) << "within the default tolerance of 1";
  EXPECT_FALSE(find("metrics.center_height_A").pass);  // 9 A ridge top vs ~1.5 A
  EXPECT_TRUE(find("metrics.z_conformed_A").pass) << "not checked by default (inf)";
  // The difference field is b - a on the common area.
  EXPECT_GT(p.field.rmse_A, 0.5);
  bool listed = false;
  for (const std::string& f : p.failures)
    listed = listed || f.find("metrics.joined_particle_pairs") != std::string::npos;
  EXPECT_TRUE(listed);
  // Loosen everything that failed: now it passes.
  compare::Tolerances t = compare::default_tolerances();
  for (const auto& c : p.checks)
    if (!c.pass) compare::apply_tolerance_override(t, c.name + "=inf");
  EXPECT_TRUE(compare::score_pair(a, b, t).pass);
}

TEST(Scores, WrinkleFeaturesOfASheetThatIsNotAttachedAreNotScored) {
  // The pair of the test above; now the run without the ridge rests on the particles (not
  // attached): its missing join is not a difference of wrinkles, so the joined-pairs check is
  // reported but not scored, while the heights still are.
  const auto& s = pair_scenario();
  const auto a = measured("cg", s, pair_field);
  auto other = [](double x, double y) {
    return 1.5 * std::exp(-(x * x + y * y) / 20000.0) +
           std::max(tent(x, y, -75, 0, 20, 12), tent(x, y, 75, 0, 20, 12));
  };
  auto b = measured("tent", s, other);
  b.attached = false;
  const compare::PairScores p = compare::score_pair(a, b, compare::default_tolerances());
  auto find = [&](const std::string& name) -> const compare::Check& {
    for (const auto& c : p.checks)
      if (c.name == name) return c;
    throw std::runtime_error("no check " + name);
  };
  const compare::Check& joined = find("metrics.joined_particle_pairs");
  EXPECT_FALSE(joined.scored);
  EXPECT_TRUE(joined.pass);
  EXPECT_EQ(joined.value, 1) << "the value is still reported";
  EXPECT_NE(joined.note.find("no sheet attached in tent"), std::string::npos) << joined.note;
  EXPECT_FALSE(find("metrics.ridge_count").scored);
  EXPECT_TRUE(find("metrics.center_height_A").scored);
  EXPECT_FALSE(find("metrics.center_height_A").pass) << "heights are scored: still a FAIL";
  EXPECT_FALSE(p.pass);
  for (const std::string& f : p.failures)
    EXPECT_EQ(f.find("joined_particle_pairs"), std::string::npos) << f;
  // Both attached (the default): scored, as above.
  b.attached = true;
  for (const auto& c : compare::score_pair(a, b, compare::default_tolerances()).checks)
    EXPECT_TRUE(c.scored) << c.name;
}

TEST(Tolerances, FileAndOverridesAreStrict) {
  TempDir dir("delam-tol");
  write_text(dir / "t.toml",
             "format = \"delam-tolerances\"\nversion = 1\n[height]\nrmse_A = "
             "0.5\n[metrics]\nmax_height_A = inf\n");
  const compare::Tolerances t = compare::read_tolerances(dir / "t.toml");
  EXPECT_EQ(t.value.at("height.rmse_A"), 0.5);
  EXPECT_TRUE(std::isinf(t.value.at("metrics.max_height_A")));
  EXPECT_EQ(t.value.at("height.pearson_r_min"), 0.8) << "unset keys keep their defaults";
  auto error_of = [&](const std::string& text) {
    write_text(dir / "bad.toml", text);
    try {
      compare::read_tolerances(dir / "bad.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string unknown =
      error_of("format = \"delam-tolerances\"\nversion = 1\n[height]\nrmse = 0.5\n");
  EXPECT_NE(unknown.find("bad.toml:4"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("height.rmse"), std::string::npos) << unknown;
  const std::string version = error_of("format = \"delam-tolerances\"\nversion = 2\n");
  EXPECT_NE(version.find("version = 2"), std::string::npos) << version;
  const std::string negative =
      error_of("format = \"delam-tolerances\"\nversion = 1\n[metrics]\nmax_height_A = -1\n");
  EXPECT_NE(negative.find("max_height_A"), std::string::npos) << negative;
  const std::string format = error_of("format = \"other\"\nversion = 1\n");
  EXPECT_NE(format.find("delam-tolerances"), std::string::npos) << format;
  compare::Tolerances o = compare::default_tolerances();
  compare::apply_tolerance_override(o, "height.rmse_A=1.25");
  EXPECT_EQ(o.value.at("height.rmse_A"), 1.25);
  EXPECT_THROW(compare::apply_tolerance_override(o, "height.rms=1"), Error);
  EXPECT_THROW(compare::apply_tolerance_override(o, "height.rmse_A=abc"), Error);
  EXPECT_THROW(compare::apply_tolerance_override(o, "height.rmse_A"), Error);
}

// The metric table (compare/metric_table.hpp) is what the scores use: every default tolerance,
// every check's name, kind and tolerance come from its rows.
TEST(MetricTable, ScoresUseTheTablesKeysDefaultsAndKinds) {
  const compare::Tolerances t = compare::default_tolerances();
  ASSERT_EQ(t.value.size(), compare::kMetrics.size());
  for (const compare::MetricInfo& m : compare::kMetrics) {
    ASSERT_TRUE(t.value.count(std::string(m.key))) << m.key;
    EXPECT_EQ(t.value.at(std::string(m.key)), m.default_tolerance) << m.key;
    EXPECT_EQ(m.definition.find('|'), std::string_view::npos) << m.key << ": breaks the docs table";
  }
  const auto& s = pair_scenario();
  const auto a = measured("a", s, pair_field), b = measured("b", s, pair_field);
  const compare::PairScores p = compare::score_pair(a, b, t);
  ASSERT_GE(p.checks.size(), 15u);  // height, profile, wrinkle and edge checks of an open pair
  for (const compare::Check& c : p.checks) {
    const compare::MetricInfo* row = nullptr;
    for (const compare::MetricInfo& m : compare::kMetrics)
      if (m.key == c.name) row = &m;
    ASSERT_NE(row, nullptr) << c.name;
    EXPECT_EQ(c.kind, compare::kind_name(row->kind)) << c.name;
    EXPECT_EQ(c.tolerance, row->default_tolerance) << c.name;
  }
  EXPECT_EQ(p.checks.front().name, "height.common_fraction_min");
  EXPECT_EQ(p.checks.front().kind, "min");
  // The study report's per-case table: the keys it showed before the table existed.
  EXPECT_EQ(compare::case_table_keys(),
            (std::vector<std::string>{"z_conformed_A", "delaminated_fraction", "max_height_A",
                                      "center_height_A", "mean_ridges_per_particle"}));
}

// docs/compare.md's tolerance table is the table's rendering, between its two marker lines.
TEST(MetricTable, DocsTableMatchesTheTable) {
  const std::string doc = read_text(std::filesystem::path(DELAM_SOURCE_DIR) / "docs/compare.md");
  const std::string begin = "<!-- metric table: begin -->\n", end = "<!-- metric table: end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "docs/compare.md has no line " << begin;
  ASSERT_NE(e, std::string::npos) << "docs/compare.md has no line " << end;
  ASSERT_LT(b, e);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), compare::tolerance_table_markdown())
      << "paste this between the markers of docs/compare.md:\n"
      << compare::tolerance_table_markdown();
}

}  // namespace
}  // namespace delam::test
