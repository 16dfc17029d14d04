// `delam compare`: runs of one scenario measured on one grid, optionally registered, scored
// pairwise against the first (scores.json/csv, compare.h5, the CSV tables and figures).
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/version.hpp"
#include "delam/compare/report.hpp"
#include "delam/io/hdf5.hpp"
#include "measure_files.hpp"

namespace delam::compare {
namespace fs = std::filesystem;
using detail::csv_num;
using detail::log_line;
using detail::make_plots;
using detail::nuclei_csv;
using detail::num;
using detail::particles_csv;
using detail::print_summary;
using detail::profiles_csv;
using detail::ridges_csv;
using detail::stress_csv;
using detail::write_grid;
using detail::write_run;
using nlohmann::json;

namespace {

/// Refuses a run of another scenario than the reference's: compare needs the same name, sheet
/// (size, boundary), particles (centres within 1e-6 nm, as each run records them: A in
/// setup.json, nm in summary.json; diameters) and nucleus count; model parameters may differ.
void check_same_scenario(const scenario::Scenario& s, const fs::path& path,
                         const scenario::Scenario& ref_s, const fs::path& ref_path) {
  bool same =
      s.name == ref_s.name && s.sheet.size_nm.x == ref_s.sheet.size_nm.x &&
      s.sheet.size_nm.y == ref_s.sheet.size_nm.y && s.sheet.boundary == ref_s.sheet.boundary &&
      s.particles.size() == ref_s.particles.size() && s.nuclei.size() == ref_s.nuclei.size();
  for (std::size_t p = 0; same && p < s.particles.size(); ++p)
    same = std::abs(s.particles[p].center_nm.x - ref_s.particles[p].center_nm.x) < 1e-6 &&
           std::abs(s.particles[p].center_nm.y - ref_s.particles[p].center_nm.y) < 1e-6 &&
           s.particles[p].diameter_nm == ref_s.particles[p].diameter_nm;
  if (!same)
    throw InputError(
        s.source.string(), 0,
        fmt::format(
            "scenario \"{}\" of {} is not scenario \"{}\" of {} (compare runs of one scenario)",
            s.name, path.string(), ref_s.name, ref_path.string()));
}

/// Loads and measures one more run on the reference's grid: of the reference's scenario, with
/// a label unique among `labels` (suffix _2, _3, ...), registered onto the reference (rigid
/// in-plane transform, then measured again) when o.register_runs.
MeasuredRun measure_other_run(const fs::path& path, const fs::path& ref_path,
                              const MeasuredRun& ref, const CompareOptions& o,
                              std::set<std::string>& labels, std::ostream* log) {
  const Grid& grid = ref.m.field.grid;
  MeasureOptions mo = o.measure;
  MeasuredRun r;
  log_line(log, fmt::format("reading {}", path.string()));
  r.run = load_run(path, mo.load);
  check_same_scenario(r.run.scenario, path, ref.run.scenario, ref_path);
  std::string label = r.run.sheet.label;
  for (int n = 2; labels.count(label); ++n) label = fmt::format("{}_{}", r.run.sheet.label, n);
  labels.insert(label);
  r.run.sheet.label = label;
  log_line(log, fmt::format("  {}: {} {} atoms from {} (step {}, {})", label,
                            r.run.sheet.ids.size(), r.run.sheet.model, r.run.sheet.source,
                            r.run.sheet.step, r.run.sheet.coordinates));
  measure_loaded(r, mo, grid, log);
  if (o.register_runs) {
    const RigidTransform t = register_fields(ref.m.field, r.m.field, o.registration);
    log_line(log, fmt::format("  {}: registered onto {}: x' = R({:.4f} deg) x + ({:.3f}, {:.3f}) "
                              "A; RMS dh {:.3f} -> {:.3f} A",
                              label, ref.m.label, t.theta_deg, t.tx_A, t.ty_A, t.rms_before_A,
                              t.rms_after_A));
    apply_transform(r.run.sheet, t);
    measure_loaded(r, mo, grid, log);
    r.registration = t;
  }
  return r;
}

/// Every run scored against the first (score_pair); pass when every pair passes.
CompareResult score_runs(const std::vector<MeasuredRun>& runs, const Tolerances& tol) {
  CompareResult result;
  for (std::size_t k = 1; k < runs.size(); ++k) {
    PairScores p = score_pair(runs[0].m, runs[k].m, tol);
    result.pass = result.pass && p.pass;
    result.failures.insert(result.failures.end(), p.failures.begin(), p.failures.end());
    result.pairs.push_back(std::move(p));
  }
  return result;
}

/// scores.json (format delam-scores, version 1): the tolerances, verdict, failures and, per
/// pair, the field scores (A), profile RMSEs (A) and every check.
json scores_json(const Tolerances& tol, const CompareResult& result) {
  json scores = {{"format", "delam-scores"},
                 {"version", 1},
                 {"delam_version", std::string(version())},
                 {"tolerances_source", tol.source},
                 {"pass", result.pass},
                 {"failures", result.failures}};
  json tj = json::object();
  for (const auto& [k, v] : tol.value) tj[k] = std::isinf(v) ? json("inf") : json(v);
  scores["tolerances"] = tj;
  json pairs = json::array();
  for (const PairScores& p : result.pairs) {
    json checks = json::array();
    for (const Check& c : p.checks)
      checks.push_back({{"name", c.name},
                        {"a", num(c.a)},
                        {"b", num(c.b)},
                        {"value", num(c.value)},
                        {"kind", c.kind},
                        {"tolerance", std::isinf(c.tolerance) ? json("inf") : json(c.tolerance)},
                        {"pass", c.pass},
                        {"scored", c.scored},
                        {"note", c.note}});
    json profiles = json::array();
    for (const ProfileScore& ps : p.profiles)
      profiles.push_back({{"name", ps.name}, {"samples", ps.samples}, {"rmse_A", num(ps.rmse_A)}});
    pairs.push_back({{"reference", p.reference},
                     {"other", p.other},
                     {"pass", p.pass},
                     {"field",
                      {{"common_cells", p.field.common_cells},
                       {"common_fraction", num(p.field.common_fraction)},
                       {"rmse_A", num(p.field.rmse_A)},
                       {"max_abs_dh_A", num(p.field.max_abs_dh_A)},
                       {"pearson_r", num(p.field.pearson_r)},
                       {"mean_dh_A", num(p.field.mean_dh_A)}}},
                     {"profiles", profiles},
                     {"checks", checks},
                     {"failures", p.failures}});
  }
  scores["pairs"] = pairs;
  return scores;
}

/// scores.csv: one row per check of every pair.
std::string scores_csv(const CompareResult& result) {
  std::string csv = "reference,other,check,a,b,value,kind,tolerance,pass,note\n";
  for (const PairScores& p : result.pairs)
    for (const Check& c : p.checks)
      csv += fmt::format("{},{},{},{},{},{},{},{},{},\"{}\"\n", p.reference, p.other, c.name,
                         csv_num(c.a), csv_num(c.b), csv_num(c.value), c.kind,
                         std::isinf(c.tolerance) ? "inf" : csv_num(c.tolerance),
                         !c.scored ? "not scored"
                         : c.pass  ? "pass"
                                   : "FAIL",
                         c.note);
  return csv;
}

/// compare.h5 (format delam-compare): the scenario, the grid, every run's measurement, the
/// height differences other - reference per pair ([ny, nx], A) and scores.json as text.
void write_compare_h5(const fs::path& file, const scenario::Scenario& ref_s, const Grid& grid,
                      const std::vector<MeasuredRun>& runs, const CompareResult& result,
                      const json& scores) {
  io::h5::Node f = io::h5::create_file(file);
  f.attr("format", std::string_view("delam-compare"));
  f.attr("format_version", static_cast<std::int64_t>(kMeasureFormatVersion));
  f.attr("delam_version", std::string(version()));
  f.attr("scenario_name", ref_s.name);
  f.attr("scenario", ref_s.text);
  std::vector<std::string> order;
  for (const MeasuredRun& r : runs) order.push_back(r.m.label);
  f.attr("runs", order);
  write_grid(f, grid);
  io::h5::Node rg = f.create_group("runs");
  for (const MeasuredRun& r : runs) write_run(rg, r.m.label, r);
  io::h5::Node dg = f.create_group("differences");
  const std::vector<std::uint64_t> shape{static_cast<std::uint64_t>(grid.ny),
                                         static_cast<std::uint64_t>(grid.nx)};
  for (const PairScores& p : result.pairs) {
    const std::string name = p.other + "_minus_" + p.reference;
    dg.write(name, std::span<const double>(p.field.dh), shape);
    dg.attr("unit", std::string_view("angstrom"), name);
    dg.attr("reference", p.reference, name);
    dg.attr("other", p.other, name);
  }
  f.write_string("scores_json", scores.dump(2));
}

/// The report: each run's summary, each pair's field scores and verdict, the failures and the
/// overall verdict.
void print_comparison(std::ostream& report, const std::vector<MeasuredRun>& runs,
                      const CompareResult& result, const fs::path& dir) {
  for (const MeasuredRun& r : runs) print_summary(report, r);
  for (const PairScores& p : result.pairs)
    fmt::print(report,
               "{} vs {}: RMSE {:.3f} A, max |dh| {:.3f} A, Pearson r {:.4f} over {:.1f} % common "
               "area: {}\n",
               p.other, p.reference, p.field.rmse_A, p.field.max_abs_dh_A, p.field.pearson_r,
               100 * p.field.common_fraction, p.pass ? "PASS" : "FAIL");
  for (const std::string& f : result.failures) fmt::print(report, "  failed: {}\n", f);
  fmt::print(report, "verdict: {}\nresults written to {}\n", result.pass ? "PASS" : "FAIL",
             fs::absolute(dir).string());
}

}  // namespace

CompareResult run_compare(const std::vector<fs::path>& paths, const fs::path& dir,
                          const CompareOptions& o, std::ostream& report) {
  if (paths.size() < 2) throw Error("compare needs at least two runs");
  Tolerances tol = o.tolerances.empty() ? default_tolerances() : read_tolerances(o.tolerances);
  for (const std::string& a : o.overrides) apply_tolerance_override(tol, a);
  StagedDirectory staged(dir, ExistingOutput::refuse);
  std::ostream* log = o.measure.quiet ? nullptr : &std::cerr;

  std::vector<MeasuredRun> runs;
  runs.reserve(paths.size());  // ref_s below refers into runs[0]
  runs.push_back(measure_run(paths[0], o.measure, nullptr, log));
  const Grid grid = runs[0].m.field.grid;
  if (o.register_runs) check_registration_options(grid, o.registration);  // before the work
  const scenario::Scenario& ref_s = runs[0].run.scenario;
  std::set<std::string> labels{runs[0].m.label};
  for (std::size_t k = 1; k < paths.size(); ++k)
    runs.push_back(measure_other_run(paths[k], paths[0], runs[0], o, labels, log));

  const CompareResult result = score_runs(runs, tol);
  const fs::path tmp = staged.path();
  const json scores = scores_json(tol, result);
  write_compare_h5(tmp / "compare.h5", ref_s, grid, runs, result, scores);
  json metrics = {{"format", "delam-compare-metrics"},
                  {"version", kMeasureFormatVersion},
                  {"runs", json::array()}};
  for (const MeasuredRun& r : runs) metrics["runs"].push_back(json::parse(metrics_json_text(r)));
  write_file_atomically(tmp / "metrics.json", metrics.dump(2) + "\n");
  write_file_atomically(tmp / "scores.json", scores.dump(2) + "\n");
  write_file_atomically(tmp / "scores.csv", scores_csv(result));
  std::vector<const MeasuredRun*> list;
  for (const MeasuredRun& r : runs) list.push_back(&r);
  write_file_atomically(tmp / "ridges.csv", ridges_csv(list));
  write_file_atomically(tmp / "particles.csv", particles_csv(list));
  write_file_atomically(tmp / "nuclei.csv", nuclei_csv(list));
  write_file_atomically(tmp / "profiles.csv", profiles_csv(list));
  write_file_atomically(tmp / "stress_slices.csv", stress_csv(list));
  if (o.measure.plots) make_plots("compare", tmp / "compare.h5", tmp, log);
  staged.commit();
  print_comparison(report, runs, result, dir);
  return result;
}

}  // namespace delam::compare
