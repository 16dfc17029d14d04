#pragma once
// `delam measure` and `delam compare`: load, measure, score, and write DIR (built as
// DIR.partial and renamed when complete): HDF5 (format delam-measure / delam-compare, version
// 1), metrics.json, CSV tables and PNG figures (matplotlib through /usr/bin/python3).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "delam/compare/height.hpp"
#include "delam/compare/profiles.hpp"
#include "delam/compare/registration.hpp"
#include "delam/compare/scores.hpp"
#include "delam/compare/sheet.hpp"
#include "delam/compare/surface.hpp"
#include "delam/compare/wrinkles.hpp"

namespace delam::compare {

inline constexpr int kMeasureFormatVersion = 1;

struct MeasureOptions {
  LoadOptions load;
  double grid_spacing_A = 5.0;
  WrinkleOptions wrinkles;
  ConformedOptions conformed;
  std::optional<std::pair<int, int>> pair;  ///< particle pair of the default profiles
  std::vector<ProfileLine> extra_lines;     ///< --line profiles
  double profile_step_A = 0;                ///< 0: half the grid spacing
  bool plots = true;
  bool quiet = false;
};

/// The options of `delam measure` / `delam compare` (and delam.measure / delam.compare in
/// Python) as typed values: the one place they become MeasureOptions.
struct MeasureRequest {
  std::string scenario, model, label;  ///< --scenario, --model (run id or alias), --label
  std::int64_t frame = -1;             ///< dump / H5MD frame (0 first, -1 last)
  double grid_spacing = 5.0;           ///< A
  double threshold = 2.0;              ///< wrinkle threshold, A
  double min_ridge_length = 2.0;       ///< nm
  double profile_step = 0;             ///< A; 0: half the grid spacing
  std::optional<double> z_conformed;   ///< A; unset: from the run
  std::optional<std::pair<int, int>> pair;
  std::vector<std::array<double, 4>> lines;  ///< extra profiles, [x0, y0, x1, y1] nm
  std::vector<int> sheet_types;
  int threads = 1;
  bool plots = true, quiet = false, allow_incomplete = false;
};

/// `r` as MeasureOptions. Refuses (delam::Error naming `key_prefix` + "label" / "model", e.g.
/// "--label") a label that cannot name files and an unknown model before any work.
MeasureOptions measure_options(const MeasureRequest& r, std::string_view key_prefix);

struct MeasuredRun {
  LoadedRun run;
  std::string triangulation;
  ConformedLevel conformed;
  RunMeasurement m;
  std::optional<RigidTransform> registration;
};

/// Measure one run on `grid` (or on its scenario's grid when null), after applying
/// `transform` to its positions when given.
MeasuredRun measure_run(const std::filesystem::path& run, const MeasureOptions& o,
                        const Grid* grid = nullptr, std::ostream* log = nullptr);

/// Re-measure an already loaded run (used after registration moved its atoms).
void measure_loaded(MeasuredRun& r, const MeasureOptions& o, const Grid& grid,
                    std::ostream* log = nullptr);

/// `delam measure RUN -o DIR`.
void run_measure(const std::filesystem::path& run, const std::filesystem::path& dir,
                 const MeasureOptions& o, std::ostream& report);

struct CompareOptions {
  MeasureOptions measure;
  std::filesystem::path tolerances;    ///< empty: defaults
  std::vector<std::string> overrides;  ///< "table.key=value"
  bool register_runs = false;
  RegistrationOptions registration;
};

struct CompareResult {
  bool pass = true;
  std::vector<PairScores> pairs;
  std::vector<std::string> failures;
};

/// `delam compare RUN_A RUN_B [...] -o DIR`: every run against the first.
CompareResult run_compare(const std::vector<std::filesystem::path>& runs,
                          const std::filesystem::path& dir, const CompareOptions& o,
                          std::ostream& report);

/// The metrics that mean nothing for this run's state, each with the reason (empty when the
/// sheet is attached): with no sheet attached, ridges, joins, nuclei and sigma_zz/Tr. They are
/// null in metrics.json and named in the printed summary.
std::vector<std::pair<std::string, std::string>> not_meaningful(const MeasuredRun& r);

/// The metrics.json object of one run (keys as in docs/compare.md), serialized.
std::string metrics_json_text(const MeasuredRun& r);

/// Where plots.py is: $DELAM_PLOTS_SCRIPT, <binary>/../share/delam/plots.py, or the source tree.
std::filesystem::path plots_script();

}  // namespace delam::compare
