#include "delam/compare/report.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/process.hpp"
#include "delam/common/version.hpp"
#include "delam/io/hdf5.hpp"
#include "delam/scenario/identity.hpp"
#include "measure_files.hpp"

#ifndef DELAM_COMPARE_PYTHON_DIR
#define DELAM_COMPARE_PYTHON_DIR ""
#endif

namespace delam::compare {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

void log_line(std::ostream* log, const std::string& s) {
  if (log) {
    *log << s << '\n';
    log->flush();
  }
}

}  // namespace

void measure_loaded(MeasuredRun& r, const MeasureOptions& o, const Grid& grid, std::ostream* log) {
  const SheetState& sh = r.run.sheet;
  const scenario::Scenario& s = r.run.scenario;
  const Triangulation tri = sheet_triangulation(sh, s);
  r.triangulation = fmt::format("{} ({} triangles)", tri.method, tri.triangles.size());
  r.conformed = measure_z_conformed(sh, s, o.conformed);
  if (r.conformed.attached)
    log_line(log, fmt::format("  {}: z_conformed = {:.3f} A ({:.0f} % of the atoms away from the "
                              "particles at that level); {}",
                              sh.label, r.conformed.z_A, 100 * r.conformed.contact_fraction,
                              r.triangulation));
  else
    log_line(log, fmt::format("  {}: no sheet attached (lowest point {:.2f} A); heights above "
                              "z = {:.3f} A; {}",
                              sh.label, r.conformed.lowest_A, r.conformed.z_A, r.triangulation));
  if (!r.conformed.attached) {
    r.run.sheet.notes.push_back(fmt::format(
        "NO SHEET ATTACHED: no atom within {:.2f} A of the substrate (lowest point {:.2f} A): the "
        "sheet rests on the particles{}; heights are above {}",
        r.conformed.contact_range_A, r.conformed.lowest_A, s.particles.empty() ? "" : " as a tent",
        o.conformed.fixed_A ? fmt::format("the given z_conformed = {} A", *o.conformed.fixed_A)
                            : std::string("the substrate plane z = 0")));
  } else if (sh.kind == SheetKind::coarse && !o.conformed.fixed_A && s.coarse.adhesion_force > 0) {
    // The CG sheet rests where the adhesion force balances the harmonic wall.
    const double expected =
        s.coarse.wall_cutoff - s.coarse.adhesion_force / (2 * s.coarse.wall_epsilon);
    if (std::abs(r.conformed.z_A - expected) > 1.0)
      r.run.sheet.notes.push_back(
          fmt::format("z_conformed = {:.2f} A, but the coarse sheet rests at {:.3f} A on the "
                      "substrate: it does not touch it (heights are relative to its own level)",
                      r.conformed.z_A, expected));
  }
  if (r.conformed.attached && r.conformed.contact_fraction < 0.25)
    r.run.sheet.notes.push_back(fmt::format(
        "only {:.0f} % of the sheet away from the particles lies at its lowest level ({:.3f} A): "
        "the sheet may not touch the substrate{}",
        100 * r.conformed.contact_fraction, r.conformed.measured_z_A,
        o.conformed.fixed_A ? "" : " (use --z-conformed to set the level)"));
  RunMeasurement& m = r.m;
  m.label = sh.label;
  m.field = build_height_field(sh, tri, grid, r.conformed.z_A);
  m.wrinkles = measure_wrinkles(m.field, s, o.wrinkles);
  m.edges = measure_edges(sh, s);
  const double step = o.profile_step_A > 0 ? o.profile_step_A : 0.5 * std::min(grid.dx, grid.dy);
  m.profiles.clear();
  for (const ProfileLine& l : default_profile_lines(s, grid, o.pair))
    m.profiles.push_back(sample_profile(m.field, l, step));
  for (const ProfileLine& l : o.extra_lines) m.profiles.push_back(sample_profile(m.field, l, step));
  m.stress = summarize_stress(m.field, m.wrinkles, step);
}

MeasuredRun measure_run(const fs::path& run, const MeasureOptions& o, const Grid* grid,
                        std::ostream* log) {
  MeasuredRun r;
  log_line(log, fmt::format("reading {}", run.string()));
  r.run = load_run(run, o.load);
  const SheetState& sh = r.run.sheet;
  log_line(log, fmt::format("  {}: {} {} atoms from {} (step {}, {})", sh.label, sh.ids.size(),
                            sh.model, sh.source, sh.step, sh.coordinates));
  const Grid g = grid ? *grid : scenario_grid(r.run.scenario, sh, o.grid_spacing_A);
  measure_loaded(r, o, g, log);
  return r;
}

// ---------------------------------------------------------------------------------------------
// metrics.json

std::vector<std::pair<std::string, std::string>> not_meaningful(const MeasuredRun& r) {
  std::vector<std::pair<std::string, std::string>> out;
  if (r.conformed.attached) return out;
  const std::string why = fmt::format(
      "no sheet is attached (no atom within {:.2f} A of the substrate, lowest point {:.2f} A)",
      r.conformed.contact_range_A, r.conformed.lowest_A);
  const std::string wrinkle =
      why +
      ": wrinkles, their ridges and joins are features of a sheet lying on the substrate; "
      "here the skeleton only traces the lifted sheet's own shape";
  for (const char* k :
       {"ridges", "ridges_per_particle", "mean_ridges_per_particle", "joined_particle_pairs"})
    out.emplace_back(k, wrinkle);
  if (!r.m.wrinkles.nuclei.empty()) {
    out.emplace_back("nuclei", wrinkle);
    out.emplace_back("nuclei_joined", wrinkle);
  }
  if (r.m.stress.available)
    out.emplace_back("stress.sigma_zz_over_trace",
                     why + ": the ratio is defined on the attached sheet outside the caps");
  return out;
}

namespace {

json metrics_object(const MeasuredRun& r) {
  const RunMeasurement& m = r.m;
  const WrinkleMetrics& w = m.wrinkles;
  const SheetState& sh = r.run.sheet;
  const scenario::Scenario& s = r.run.scenario;
  json ridges = json::array();
  for (const Ridge& q : w.ridges)
    ridges.push_back({{"length_nm", num(q.length_nm)},
                      {"max_height_A", num(q.max_height_A)},
                      {"mean_height_A", num(q.mean_height_A)},
                      {"fwhm_nm", num(q.fwhm_nm)},
                      {"angle_deg", num(q.angle_deg)}});
  json nuclei = json::array();
  for (const NucleusResult& n : w.nuclei)
    nuclei.push_back({{"mu_nm", num(n.mu_nm)}, {"nu_nm", num(n.nu_nm)}, {"xi_nm", num(n.xi_nm)}});
  json pairs = json::array();
  for (const auto& p : w.joined_pairs) pairs.push_back({p[0], p[1]});
  json edges = nullptr, drift = nullptr;
  if (m.edges.applicable) {
    edges = json::array();
    for (double v : m.edges.contraction_nm) edges.push_back(num(v));
    drift = {num(m.edges.centroid_drift_x_nm), num(m.edges.centroid_drift_y_nm)};
  }
  double mean_rpp = kNaN;
  if (!w.ridges_per_particle.empty()) {
    mean_rpp = 0;
    for (int c : w.ridges_per_particle) mean_rpp += c;
    mean_rpp /= static_cast<double>(w.ridges_per_particle.size());
  }
  json stress = nullptr;
  if (m.stress.available)
    stress = {{"trace_min_GPa", num(m.stress.trace_min_GPa)},
              {"trace_max_GPa", num(m.stress.trace_max_GPa)},
              {"sigma_zz_over_trace_rms", num(m.stress.sigma_zz_over_trace_rms)},
              {"sigma_zz_over_trace_max", num(m.stress.sigma_zz_over_trace_max)},
              {"slice_ridge", m.stress.ridge},
              {"atom_volume_A3", sh.atom_volume_A3},
              {"atom_volume", sh.atom_volume_note}};
  json reg = nullptr;
  if (r.registration)
    reg = {{"tx_A", r.registration->tx_A},
           {"ty_A", r.registration->ty_A},
           {"theta_deg", r.registration->theta_deg},
           {"rms_before_A", num(r.registration->rms_before_A)},
           {"rms_after_A", num(r.registration->rms_after_A)}};
  const Grid& g = m.field.grid;
  const auto degenerate = not_meaningful(r);
  json attachment = {{"attached", r.conformed.attached},
                     {"lowest_point_A", num(r.conformed.lowest_A)},
                     {"contact_range_A", num(r.conformed.contact_range_A)},
                     {"attached_fraction", num(r.conformed.attached_fraction)},
                     {"not_meaningful", json::object()}};
  for (const auto& [k, why] : degenerate) attachment["not_meaningful"][k] = why;
  json out = {
      {"format", "delam-metrics"},
      {"version", kMeasureFormatVersion},
      {"delam_version", std::string(version())},
      {"run",
       {{"label", sh.label},
        {"model", sh.model},
        {"source", sh.source},
        {"step", sh.step},
        {"coordinates", sh.coordinates},
        {"atoms", sh.ids.size()},
        {"triangulation", r.triangulation},
        {"notes", sh.notes}}},
      {"scenario", scenario::identity_json(s)},
      {"grid",
       {{"x0_A", g.x0},
        {"y0_A", g.y0},
        {"dx_A", g.dx},
        {"dy_A", g.dy},
        {"nx", g.nx},
        {"ny", g.ny},
        {"periodic", g.periodic}}},
      {"threshold_A", w.threshold_A},
      {"z_conformed_A", num(m.field.z_conformed_A)},
      {"z_conformed",
       {{"method", r.conformed.method},
        {"contact_fraction", num(r.conformed.contact_fraction)},
        {"measured_A", num(r.conformed.measured_z_A)}}},
      {"delaminated_fraction", num(w.delaminated_fraction)},
      {"max_height_A", num(w.max_height_A)},
      {"center_height_A", num(w.center_height_A)},
      {"center_nm", {w.center_x_A / 10, w.center_y_A / 10}},
      {"ridges", ridges},
      {"ridges_per_particle", w.ridges_per_particle},
      {"mean_ridges_per_particle", num(mean_rpp)},
      {"joined_particle_pairs", pairs},
      {"nuclei", nuclei},
      {"nuclei_joined", w.nuclei_joined},
      {"edge_contraction_nm", edges},
      {"centroid_drift_nm", drift},
      {"stress", stress},
      {"registration", reg},
      {"sheet_attached", r.conformed.attached},
      {"attachment", attachment},
  };
  // A metric that means nothing for this state is null, never a number that looks like a result.
  for (const auto& [k, why] : degenerate) {
    if (k == "stress.sigma_zz_over_trace") {
      if (out["stress"].is_object()) {
        out["stress"]["sigma_zz_over_trace_rms"] = nullptr;
        out["stress"]["sigma_zz_over_trace_max"] = nullptr;
      }
    } else {
      out[k] = nullptr;
    }
  }
  return out;
}

}  // namespace

std::string metrics_json_text(const MeasuredRun& r) { return metrics_object(r).dump(2) + "\n"; }

namespace {

using detail::csv_num;
using detail::nuclei_csv;
using detail::particles_csv;
using detail::profiles_csv;
using detail::ridges_csv;
using detail::stress_csv;
using detail::write_grid;
using detail::write_run;

// ---------------------------------------------------------------------------------------------
// plots

void make_plots(const std::string& mode, const fs::path& h5, const fs::path& dir,
                std::ostream* log) {
  const fs::path script = plots_script();
  const char* py = std::getenv("DELAM_PYTHON");
  std::vector<std::string> argv{py && *py ? py : "/usr/bin/python3", script.string(), mode,
                                h5.string(), dir.string()};
  std::string output;
  const ProcessResult res = run_process(argv, {}, [&](std::string_view line) {
    output.append(line);
    output.push_back('\n');
  });
  if (!res.ok()) {
    // plots.py ends every failure with one "plots.py: Type: message" line; other failures (a
    // missing module, a crash) end with their own last line.
    std::string last;
    std::size_t end = output.find_last_not_of(" \n\r\t");
    if (end != std::string::npos) {
      const std::size_t start = output.rfind('\n', end);
      last = output.substr(start == std::string::npos ? 0 : start + 1,
                           end + 1 - (start == std::string::npos ? 0 : start + 1));
    }
    if (last.size() > 400) last = last.substr(0, 400) + "...";
    throw Error(fmt::format("{}: plotting failed ({}): {} (use --no-plots to skip figures)",
                            script.string(), res.describe(), one_line(last)));
  }
  log_line(log, one_line(output));
}

void print_summary(std::ostream& out, const MeasuredRun& r) {
  const auto& w = r.m.wrinkles;
  fmt::print(out,
             "{} ({}): z_conformed {:.3f} A, delaminated {:.2f} % (h > {} A), max height {:.2f} A, "
             "centre height {:.2f} A\n",
             r.m.label, r.run.sheet.model, r.m.field.z_conformed_A, 100 * w.delaminated_fraction,
             w.threshold_A, w.max_height_A, w.center_height_A);
  const auto degenerate = not_meaningful(r);
  if (!degenerate.empty()) {
    std::vector<std::string> keys;
    for (const auto& kv : degenerate) keys.push_back(kv.first);
    fmt::print(out,
               "  NO SHEET ATTACHED: lowest point {:.2f} A, no atom within {:.2f} A of the "
               "substrate; not meaningful (null in metrics.json): {}\n",
               r.conformed.lowest_A, r.conformed.contact_range_A, fmt::join(keys, ", "));
  } else {
    fmt::print(out, "  {} ridge(s); ridges per particle [{}]; joined pairs:", w.ridges.size(),
               fmt::join(w.ridges_per_particle, ", "));
    for (const auto& p : w.joined_pairs) fmt::print(out, " ({},{})", p[0], p[1]);
    fmt::print(out, "\n");
  }
  for (std::size_t k = 0; k < w.nuclei.size() && degenerate.empty(); ++k)
    fmt::print(out, "  nucleus {}: mu {:.2f} nm, nu {:.2f} nm, xi {:.2f} nm{}\n", k,
               w.nuclei[k].mu_nm, w.nuclei[k].nu_nm, w.nuclei[k].xi_nm,
               w.nuclei[k].grown ? "" : " (no wrinkle beyond its end)");
  if (!w.nuclei.empty() && degenerate.empty())
    fmt::print(out, "  nuclei {}\n", w.nuclei_joined ? "joined" : "avoiding");
  if (r.m.edges.applicable)
    fmt::print(out,
               "  edge contraction (x-, x+, y-, y+) [{:.3f}, {:.3f}, {:.3f}, {:.3f}] nm, centroid "
               "drift ({:.3f}, {:.3f}) nm\n",
               r.m.edges.contraction_nm[0], r.m.edges.contraction_nm[1],
               r.m.edges.contraction_nm[2], r.m.edges.contraction_nm[3],
               r.m.edges.centroid_drift_x_nm, r.m.edges.centroid_drift_y_nm);
  if (r.m.stress.available) {
    fmt::print(out, "  stress trace [{:.3g}, {:.3g}] GPa; ", r.m.stress.trace_min_GPa,
               r.m.stress.trace_max_GPa);
    if (!degenerate.empty())
      fmt::print(out, "sigma_zz/Tr not meaningful (no sheet attached)\n");
    else if (std::isnan(r.m.stress.sigma_zz_over_trace_rms))
      fmt::print(out, "sigma_zz/Tr undefined (no attached sheet outside the caps)\n");
    else
      fmt::print(out, "sigma_zz/Tr {:.3g} (RMS), {:.3g} (max)\n",
                 r.m.stress.sigma_zz_over_trace_rms, r.m.stress.sigma_zz_over_trace_max);
  }
  for (const std::string& n : r.run.sheet.notes) fmt::print(out, "  note: {}\n", n);
}

}  // namespace

fs::path plots_script() {
  if (const char* env = std::getenv("DELAM_PLOTS_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "delam" / "plots.py";
    if (fs::exists(installed)) return installed;
  }
  const fs::path source = fs::path(DELAM_COMPARE_PYTHON_DIR) / "plots.py";
  if (!std::string(DELAM_COMPARE_PYTHON_DIR).empty() && fs::exists(source)) return source;
  throw Error(
      "plots.py not found (looked in $DELAM_PLOTS_SCRIPT, <delam>/../share/delam/, the source "
      "tree); use --no-plots");
}

void run_measure(const fs::path& run, const fs::path& dir, const MeasureOptions& o,
                 std::ostream& report) {
  StagedDirectory staged(dir, ExistingOutput::refuse);
  // Progress to stderr, results to `report`.
  std::ostream* log = o.quiet ? nullptr : &std::cerr;
  MeasuredRun r = measure_run(run, o, nullptr, log);
  const fs::path tmp = staged.path();
  {
    io::h5::Node f = io::h5::create_file(tmp / "measure.h5");
    f.attr("format", std::string_view("delam-measure"));
    f.attr("format_version", static_cast<std::int64_t>(kMeasureFormatVersion));
    f.attr("delam_version", std::string(version()));
    f.attr("scenario_name", r.run.scenario.name);
    f.attr("scenario", r.run.scenario.text);
    write_grid(f, r.m.field.grid);
    io::h5::Node runs = f.create_group("runs");
    write_run(runs, r.m.label, r);
  }
  write_file_atomically(tmp / "metrics.json", metrics_json_text(r));
  const std::vector<const MeasuredRun*> list{&r};
  write_file_atomically(tmp / "ridges.csv", ridges_csv(list));
  write_file_atomically(tmp / "particles.csv", particles_csv(list));
  write_file_atomically(tmp / "nuclei.csv", nuclei_csv(list));
  write_file_atomically(tmp / "profiles.csv", profiles_csv(list));
  write_file_atomically(tmp / "stress_slices.csv", stress_csv(list));
  if (o.plots) make_plots("measure", tmp / "measure.h5", tmp, log);
  staged.commit();
  print_summary(report, r);
  fmt::print(report, "results written to {}\n", fs::absolute(dir).string());
}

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
                         c.pass ? "pass" : "FAIL", c.note);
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
