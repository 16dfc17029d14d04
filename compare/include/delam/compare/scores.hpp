#pragma once
// Scores between two measured runs of one scenario and the pass/fail verdict.
//
// Tolerance file (TOML, format "delam-tolerances", version 1); every key optional, `inf`
// disables a check (it is still reported):
//   format = "delam-tolerances"
//   version = 1
//   [height] / [metrics] / [stress]: one key per metric of the metric table (metric_table.hpp,
//   kMetrics: "height.rmse_A" is `rmse_A` in [height]), with its unit and default there.
// Flags override single keys as "table.key=value" (e.g. "height.rmse_A=1.5").
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "delam/compare/height.hpp"
#include "delam/compare/profiles.hpp"
#include "delam/compare/wrinkles.hpp"

namespace delam::compare {

inline constexpr int kTolerancesVersion = 1;

struct Tolerances {
  std::map<std::string, double> value;  ///< "height.rmse_A" -> 2.0, ...
  std::string source = "defaults";
};

/// The defaults: every metric of kMetrics at its default_tolerance (docs/compare.md).
Tolerances default_tolerances();
/// Defaults overlaid with a tolerance file; unknown keys, wrong types and versions are
/// delam::InputError naming file, line and key.
Tolerances read_tolerances(const std::filesystem::path& file);
/// Apply "table.key=value"; throws delam::Error for an unknown key or a bad number.
void apply_tolerance_override(Tolerances& t, const std::string& assignment);

/// Everything measured on one run that the scores compare.
struct RunMeasurement {
  std::string label;
  HeightField field;
  WrinkleMetrics wrinkles;
  EdgeReport edges;
  std::vector<Profile> profiles;
  StressSummary stress;
  /// Some of the sheet lies on the substrate (ConformedLevel::attached). Without it the wrinkle
  /// features (ridges, joins, nuclei) are the lifted sheet's own shape, and checks on them are
  /// not scored (Check::scored).
  bool attached = true;
};

struct FieldScores {
  std::size_t common_cells = 0;
  double common_fraction = 0;  ///< common cells / cells defined in either run
  double rmse_A = 0, max_abs_dh_A = 0, pearson_r = 0, mean_dh_A = 0;
  Field dh;  ///< b - a on the common area, NaN elsewhere
};
/// Height-field scores of b against a (same grid) over the cells where both are defined.
FieldScores score_fields(const HeightField& a, const HeightField& b);

struct ProfileScore {
  std::string name;
  std::size_t samples = 0;
  double rmse_A = 0;
};

/// One comparison: `value` is |b - a| (or r for pearson, the common fraction, ...), checked
/// against `tolerance` (`kind` "max" = value <= tol, "min" = value >= tol, from kMetrics).
struct Check {
  std::string name;  ///< tolerance key
  double a = 0, b = 0, value = 0, tolerance = 0;
  std::string kind = "max";
  bool pass = true;
  /// false: the check is not meaningful for this pair (a wrinkle feature of a sheet that is not
  /// attached in one run); it is reported with its value and the reason in `note`, and it does
  /// not enter the verdict (pass stays true, like a check with an infinite tolerance).
  bool scored = true;
  std::string note;
};

struct PairScores {
  std::string reference, other;
  FieldScores field;
  std::vector<ProfileScore> profiles;
  std::vector<Check> checks;
  bool pass = true;
  std::vector<std::string> failures;  ///< one line per failed check
};

PairScores score_pair(const RunMeasurement& a, const RunMeasurement& b, const Tolerances& t);

}  // namespace delam::compare
