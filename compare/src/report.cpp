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

#include "delam/coarse/constants.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/process.hpp"
#include "delam/common/version.hpp"
#include "delam/compare/metric_table.hpp"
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
}  // namespace

using detail::log_line;
using detail::num;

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
    const double expected = coarse::derive_constants(s).rest_height;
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
  m.attached = r.conformed.attached;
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

MeasureOptions measure_options(const MeasureRequest& r, std::string_view key_prefix) {
  // Checked before any output directory or run is touched.
  const std::string prefix(key_prefix);
  if (!r.label.empty()) check_label(prefix + "label", r.label);
  check_model_name("", prefix + "model", r.model);
  MeasureOptions o;
  o.load.scenario = r.scenario;
  o.load.frame = r.frame;
  o.load.model = r.model;
  o.load.label = r.label;
  o.load.threads = r.threads;
  o.load.allow_incomplete = r.allow_incomplete;
  o.load.sheet_types = r.sheet_types;
  o.grid_spacing_A = r.grid_spacing;
  o.wrinkles.threshold_A = r.threshold;
  o.wrinkles.min_ridge_length_nm = r.min_ridge_length;
  o.conformed.fixed_A = r.z_conformed;
  o.pair = r.pair;
  int k = 1;
  for (const auto& l : r.lines)
    o.extra_lines.push_back(
        line_from_points_nm(fmt::format("line{}", k++), l[0], l[1], l[2], l[3]));
  o.profile_step_A = r.profile_step;
  o.plots = r.plots;
  o.quiet = r.quiet;
  return o;
}

// ---------------------------------------------------------------------------------------------
// metrics.json

namespace {
/// The metrics.json key of a scored metric (the metric table's json_key).
std::string json_key(Metric m) { return std::string(info(m).json_key); }
/// The per-run mean that the study report's case table shows for a metric (ridges per particle:
/// mean_ridges_per_particle).
std::string mean_key(Metric m) { return std::string(info(m).case_table_key); }
}  // namespace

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
  for (const std::string& k :
       {std::string("ridges"), json_key(Metric::ridges_per_particle),
        mean_key(Metric::ridges_per_particle), json_key(Metric::joined_particle_pairs)})
    out.emplace_back(k, wrinkle);
  if (!r.m.wrinkles.nuclei.empty()) {
    out.emplace_back("nuclei", wrinkle);
    out.emplace_back(json_key(Metric::nuclei_joined), wrinkle);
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
      {json_key(Metric::z_conformed), num(m.field.z_conformed_A)},
      {"z_conformed",
       {{"method", r.conformed.method},
        {"contact_fraction", num(r.conformed.contact_fraction)},
        {"measured_A", num(r.conformed.measured_z_A)}}},
      {json_key(Metric::delaminated_fraction), num(w.delaminated_fraction)},
      {json_key(Metric::max_height), num(w.max_height_A)},
      {json_key(Metric::center_height), num(w.center_height_A)},
      {"center_nm", {w.center_x_A / 10, w.center_y_A / 10}},
      {"ridges", ridges},
      {json_key(Metric::ridges_per_particle), w.ridges_per_particle},
      {mean_key(Metric::ridges_per_particle), num(mean_rpp)},
      {json_key(Metric::joined_particle_pairs), pairs},
      {"nuclei", nuclei},
      {json_key(Metric::nuclei_joined), w.nuclei_joined},
      {json_key(Metric::edge_contraction), edges},
      {json_key(Metric::centroid_drift), drift},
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

namespace detail {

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

}  // namespace detail

using detail::make_plots;
using detail::nuclei_csv;
using detail::particles_csv;
using detail::print_summary;
using detail::profiles_csv;
using detail::ridges_csv;
using detail::stress_csv;
using detail::write_grid;
using detail::write_run;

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

}  // namespace delam::compare
