#pragma once
// The one table of the metrics a comparison scores (issue 25): each metric's key (the tolerance
// key, `--tol` name, scores.json/scores.csv check name), unit, one-line definition, default
// tolerance and score kind. The scores (scores.cpp: defaults, tolerance files, checks), the
// metrics writer (report.cpp: the metrics.json keys), the study report's per-case table and
// docs/compare.md's tolerance table (checked by CompareMetricTable.DocsTableMatchesTheTable)
// all read it, so that a metric's key is typed once. How to add one: docs/adding-a-metric.md.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace delam::compare {

/// How a score is checked: `max` passes when value <= tolerance, `min` when value >= tolerance.
/// An infinite tolerance always passes (the score is still reported); a NaN value fails.
enum class ScoreKind { max, min };

/// The metrics, in the table's order (also the order `--tol`'s error message lists them).
enum class Metric : std::size_t {
  height_rmse,
  height_max_abs_dh,
  height_pearson_r,
  height_profile_rmse,
  height_common_fraction,
  z_conformed,
  delaminated_fraction,
  max_height,
  center_height,
  ridge_count,
  total_ridge_length,
  mean_ridge_fwhm,
  ridges_per_particle,
  joined_particle_pairs,
  nuclei_mu,
  nuclei_nu,
  nuclei_xi,
  nuclei_joined,
  edge_contraction,
  centroid_drift,
  stress_trace_rmse,
  count_
};

/// One row of the table.
struct MetricInfo {
  Metric id;
  std::string_view key;         ///< "table.name": tolerance key and check name
  std::string_view unit;        ///< of the score and its tolerance: "A", "nm", "GPa", "1", "count"
  std::string_view definition;  ///< what the score is, for a reference run a and another run b
  double default_tolerance;     ///< infinity: reported, never fails
  ScoreKind kind;
  /// The metrics.json key holding each run's value ("" when the score is derived from several,
  /// e.g. the ridge count from `ridges`).
  std::string_view json_key;
  /// The metrics.json scalar the study report's per-case table shows for this metric ("": none).
  std::string_view case_table_key;
};

namespace detail {
inline constexpr double kOff = std::numeric_limits<double>::infinity();
}

// clang-format off
inline constexpr std::array<MetricInfo, static_cast<std::size_t>(Metric::count_)> kMetrics = {{
  {Metric::height_rmse, "height.rmse_A", "A", "RMS of h_b - h_a over the cells defined in both runs", 2.0, ScoreKind::max, "", ""},
  {Metric::height_max_abs_dh, "height.max_abs_dh_A", "A", "max abs(h_b - h_a) over the cells defined in both runs", 10.0, ScoreKind::max, "", ""},
  {Metric::height_pearson_r, "height.pearson_r_min", "1", "Pearson r of h_a and h_b over the cells defined in both runs", 0.8, ScoreKind::min, "", ""},
  {Metric::height_profile_rmse, "height.profile_rmse_A", "A", "RMS of h_b - h_a along the worst profile (samples valid in both)", 2.5, ScoreKind::max, "", ""},
  {Metric::height_common_fraction, "height.common_fraction_min", "1", "cells defined in both runs / cells defined in either", 0.8, ScoreKind::min, "", ""},
  {Metric::z_conformed, "metrics.z_conformed_A", "A", "absolute difference of z_conformed (off: each model has its own contact distance)", detail::kOff, ScoreKind::max, "z_conformed_A", "z_conformed_A"},
  {Metric::delaminated_fraction, "metrics.delaminated_fraction", "1", "absolute difference of the delaminated fraction", 0.05, ScoreKind::max, "delaminated_fraction", "delaminated_fraction"},
  {Metric::max_height, "metrics.max_height_A", "A", "absolute difference of the maximum height", 3.0, ScoreKind::max, "max_height_A", "max_height_A"},
  {Metric::center_height, "metrics.center_height_A", "A", "absolute difference of the height at the particles' centroid", 3.0, ScoreKind::max, "center_height_A", "center_height_A"},
  {Metric::ridge_count, "metrics.ridge_count", "count", "absolute difference of the number of ridges", 2, ScoreKind::max, "", ""},
  {Metric::total_ridge_length, "metrics.total_ridge_length_nm", "nm", "absolute difference of the summed ridge length", detail::kOff, ScoreKind::max, "", ""},
  {Metric::mean_ridge_fwhm, "metrics.mean_ridge_fwhm_nm", "nm", "absolute difference of the mean FWHM of the ridges whose FWHM resolves", detail::kOff, ScoreKind::max, "", ""},
  {Metric::ridges_per_particle, "metrics.ridges_per_particle", "count", "largest absolute difference of the ridges leaving a particle, over the particles", 1, ScoreKind::max, "ridges_per_particle", "mean_ridges_per_particle"},
  {Metric::joined_particle_pairs, "metrics.joined_particle_pairs", "count", "particle pairs joined by a ridge in one run only", 0, ScoreKind::max, "joined_particle_pairs", ""},
  {Metric::nuclei_mu, "metrics.nuclei_mu_nm", "nm", "largest absolute difference of a nucleus wrinkle's mu, over the nuclei", 2.0, ScoreKind::max, "", ""},
  {Metric::nuclei_nu, "metrics.nuclei_nu_nm", "nm", "largest absolute difference of a nucleus wrinkle's nu, over the nuclei", 2.0, ScoreKind::max, "", ""},
  {Metric::nuclei_xi, "metrics.nuclei_xi_nm", "nm", "largest absolute difference of a nucleus wrinkle's xi, over the nuclei", 2.0, ScoreKind::max, "", ""},
  {Metric::nuclei_joined, "metrics.nuclei_joined", "1", "1 if the nuclei's wrinkles are joined in one run only, else 0", 0, ScoreKind::max, "nuclei_joined", ""},
  {Metric::edge_contraction, "metrics.edge_contraction_nm", "nm", "largest absolute difference of the edge contraction, over the four edges (open sheets)", 1.0, ScoreKind::max, "edge_contraction_nm", ""},
  {Metric::centroid_drift, "metrics.centroid_drift_nm", "nm", "distance between the two runs' centroid drifts (open sheets)", 1.0, ScoreKind::max, "centroid_drift_nm", ""},
  {Metric::stress_trace_rmse, "stress.trace_rmse_GPa", "GPa", "RMS difference of the stress-trace maps (both runs with stress)", detail::kOff, ScoreKind::max, "", ""},
}};
// clang-format on

/// The row of `m`.
constexpr const MetricInfo& info(Metric m) { return kMetrics[static_cast<std::size_t>(m)]; }

/// The rows are in the enum's order (so that info(m).id == m).
constexpr bool table_in_enum_order() {
  for (std::size_t k = 0; k < kMetrics.size(); ++k)
    if (static_cast<std::size_t>(kMetrics[k].id) != k) return false;
  return true;
}
static_assert(table_in_enum_order(), "kMetrics rows must follow the order of enum Metric");

/// "max" or "min" (as scores.json and scores.csv write the kind).
constexpr std::string_view kind_name(ScoreKind k) { return k == ScoreKind::min ? "min" : "max"; }

/// The metrics.json keys of the study report's per-case table, in the table's order.
std::vector<std::string> case_table_keys();

/// docs/compare.md's tolerance table, generated from kMetrics (markdown, one row per metric:
/// key, unit, default, check, definition; "inf" for an infinite default).
std::string tolerance_table_markdown();

}  // namespace delam::compare
