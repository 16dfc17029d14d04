#include "delam/properties/properties.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "delam/coarse/constants.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/process.hpp"
#include "delam/common/version.hpp"
#include "delam/properties/reference_values.hpp"
#include "delam/scenario/identity.hpp"
#include "delam/scenario/models.hpp"
#include "model_experiments.hpp"

namespace delam::properties {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json elastic_json(const ElasticExperiment& e) {
  const auto& c = e.constants;
  json states = json::array();
  for (const auto& p : e.points)
    states.push_back(
        {{"exx", p.exx}, {"eyy", p.eyy}, {"energy_per_area_eV_per_A2", p.energy_per_area}});
  return {{"cell", e.cell},
          {"atoms", e.atoms},
          {"area_A2", e.area},
          {"strain_step", e.strain},
          {"C11_eV_per_A2", c.c11},
          {"C22_eV_per_A2", c.c22},
          {"C12_eV_per_A2", c.c12},
          {"C11_N_per_m", c.c11 * kEvPerA2ToNPerM},
          {"C22_N_per_m", c.c22 * kEvPerA2ToNPerM},
          {"C12_N_per_m", c.c12 * kEvPerA2ToNPerM},
          {"stencil_residual_stress_N_per_m",
           {c.sigma_xx * kEvPerA2ToNPerM, c.sigma_yy * kEvPerA2ToNPerM}},
          {"lammps_residual_stress_N_per_m",
           {e.residual_stress_N_per_m[0], e.residual_stress_N_per_m[1]}},
          {"states", states}};
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

json summary_elastic(const std::vector<ElasticExperiment>& cells) {
  const auto& c = cells.back().constants;
  json j = {{"C11_eV_per_A2", c.c11},
            {"C22_eV_per_A2", c.c22},
            {"C12_eV_per_A2", c.c12},
            {"C11_N_per_m", c.c11 * kEvPerA2ToNPerM},
            {"C22_N_per_m", c.c22 * kEvPerA2ToNPerM},
            {"C12_N_per_m", c.c12 * kEvPerA2ToNPerM},
            {"E2D_x_eV_per_A2", c.young_x()},
            {"E2D_y_eV_per_A2", c.young_y()},
            {"E2D_eV_per_A2", c.young()},
            {"E2D_N_per_m", c.young() * kEvPerA2ToNPerM},
            {"poisson_xy", c.poisson_xy()},
            {"poisson_yx", c.poisson_yx()},
            {"x_direction", "armchair (graphene) / CG rows"}};
  json list = json::array();
  for (const auto& e : cells) list.push_back(elastic_json(e));
  j["cells"] = list;
  if (cells.size() > 1) {
    const auto& a = cells.front().constants;
    j["cell_size_agreement_relative"] = {{"C11", rel(a.c11, c.c11)},
                                         {"C22", rel(a.c22, c.c22)},
                                         {"C12", rel(a.c12, c.c12)},
                                         {"E2D", rel(a.young(), c.young())}};
  }
  return j;
}

json bending_json(const BendingExperiment& b) {
  json pts = json::array(), radii = json::array();
  for (const auto& p : b.points) {
    pts.push_back({{"label", p.label},
                   {"radius_A", p.radius},
                   {"atoms", p.atoms},
                   {"energy_per_area_eV_per_A2", p.energy_per_area},
                   {"inverse_2R2_per_A2", 1 / (2 * p.radius * p.radius)},
                   {"local_kappa_eV", 2 * p.radius * p.radius * p.energy_per_area}});
    radii.push_back(p.radius);
  }
  return {{"geometry", b.geometry},
          {"fit", "E/A = kappa u + c u^2, u = 1/(2 R^2), least squares over all radii"},
          {"kappa_eV", b.fit.kappa},
          {"quartic_coefficient_eV_A2", b.fit.quartic},
          {"rms_residual_eV_per_A2", b.fit.rms_residual},
          {"kappa_linear_fit_eV", b.fit.kappa_linear},
          {"rms_residual_linear_fit_eV_per_A2", b.fit.rms_residual_linear},
          {"small_radius_deviation_relative", b.fit.small_radius_deviation},
          {"radii_A", radii},
          {"points", pts}};
}

json adhesion_json(const AdhesionExperiment& e) {
  json h = json::array(), w = json::array();
  for (const auto& p : e.curve) {
    h.push_back(p.height);
    w.push_back(p.energy_per_area);
  }
  const auto& a = e.analysis;
  json j = {{"method", e.method},
            {"curve", {{"height_A", h}, {"energy_per_area_eV_per_A2", w}}},
            {"finite_work_of_adhesion", a.finite},
            {"equilibrium_height_A", a.equilibrium_height},
            {"minimum_energy_per_area_eV_per_A2", a.minimum},
            {"tail_slope_eV_per_A3", a.tail_slope}};
  if (a.finite) {
    j["work_of_adhesion_eV_per_A2"] = a.work;
    j["work_of_adhesion_J_per_m2"] = a.work * kEvPerA2ToNPerM;
    j["range_A"] = a.range;
    j["range_definition"] = "h - h0 where E climbs back to E_far - Gamma/10";
  } else {
    j["work_of_adhesion_J_per_m2"] = nullptr;
    j["note"] = fmt::format(
        "no finite work of adhesion: the energy keeps rising by {:.4g} eV/A^3 ({:.4g} J/m^2 per "
        "A) without bound (a constant force)",
        a.tail_slope, a.tail_slope * kEvPerA2ToNPerM);
  }
  if (!e.closed_form.empty()) {
    json cf = json::array();
    double dev = 0, scale = std::abs(a.minimum);
    for (std::size_t k = 0; k < e.closed_form.size(); ++k) {
      cf.push_back(e.closed_form[k]);
      dev = std::max(dev, std::abs(e.curve[k].energy_per_area - e.closed_form[k]));
    }
    j["curve"]["closed_form_eV_per_A2"] = cf;
    j["deck_vs_closed_form_max_abs_over_depth"] = dev / scale;
  }
  if (!e.fix_force_per_area.empty())
    j["curve"]["fix_force_z_per_area_eV_per_A3"] = e.fix_force_per_area;
  if (!e.registries.empty()) {
    json rs = json::array();
    double lo = a.work, hi = a.work;
    for (const auto& r : e.registries) {
      rs.push_back({{"shift_A", {r.shift_x, r.shift_y}},
                    {"work_of_adhesion_J_per_m2", r.work * kEvPerA2ToNPerM},
                    {"equilibrium_height_A", r.equilibrium_height}});
      lo = std::min(lo, r.work);
      hi = std::max(hi, r.work);
    }
    j["other_registries"] = rs;
    j["registry_spread_J_per_m2"] = {lo * kEvPerA2ToNPerM, hi * kEvPerA2ToNPerM};
  }
  return j;
}

double particle_radius(const scenario::Scenario& s) {
  if (!s.particles.empty()) return s.particles.front().radius_A();
  if (s.particle_field) return s.particle_field->radius_A();
  return 0;
}

}  // namespace

const std::vector<std::string>& known_models() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const scenario::ModelInfo& m : scenario::models())
      if (m.in_properties) v.emplace_back(m.study_name);
    return v;
  }();
  return names;
}

std::vector<std::string> models_with_experiments() {
  std::vector<std::string> names;
  for (const detail::PropertiesModelRow& row : detail::properties_models())
    names.emplace_back(row.name);
  return names;
}

std::vector<ModelProperties> compute_properties(const scenario::Scenario& s,
                                                const PropertiesOptions& options,
                                                const fs::path& work, std::ostream& log) {
  const auto t_start = std::chrono::steady_clock::now();
  auto wants = [&](std::string_view m) {
    return std::find(options.models.begin(), options.models.end(), m) != options.models.end();
  };
  // progress: one line per experiment, with an ETA from the typical cost of each
  double planned = 0, done = 0;
  bool sheet_planned = false;
  for (const detail::PropertiesModelRow& row : detail::properties_models()) {
    if (!wants(row.name)) continue;
    planned += row.cost(options.experiments);
    if (row.airebo_sheet && !sheet_planned)
      planned += detail::airebo_sheet_cost(options.experiments), sheet_planned = true;
  }
  auto note = [&](const std::string& m, double cost) {
    done += cost;
    if (options.quiet) return;
    const double t = seconds_since(t_start);
    const double eta = done > 0 && done < planned ? t * (planned - done) / done : 0.0;
    log << fmt::format("[{:6.1f} s] {}{}\n", t, m,
                       eta > 0 ? fmt::format(" (ETA ~{:.0f} s)", eta) : "")
        << std::flush;
  };
  detail::ExperimentContext context(s, options.experiments, work, note);
  std::vector<ModelProperties> out;
  for (const detail::PropertiesModelRow& row : detail::properties_models())
    if (wants(row.name)) out.push_back(row.run(context));
  return out;
}

json properties_json(const scenario::Scenario& s, const std::vector<ModelProperties>& models,
                     double seconds) {
  json j = {{"format", "delam-properties"},
            {"version", 1},
            {"delam_version", std::string(version())},
            {"scenario", scenario::identity_json(s)},
            {"units", "A, eV; energy per area eV/A^2 (x 16.0218 = N/m = J/m^2)"},
            {"sheet_layers", s.sheet.layers},
            {"wall_seconds", seconds}};
  const double rho = graphene_density(s);
  const auto& lj = s.atomistic.lj;
  const double work_a_closed = rho * lj126_wall_depth(lj.epsilon, lj.sigma, lj.cutoff);
  const double r = particle_radius(s);
  json ms = json::object();
  const ModelProperties* native = nullptr;
  for (const auto& m : models)
    if (m.model == "coarse") native = &m;
  for (const auto& m : models) {
    json mj = {{"wall_seconds", m.seconds}};
    if (!m.sheet_from.empty()) mj["sheet_results_from_model"] = m.sheet_from;
    if (!m.notes.empty()) mj["notes"] = m.notes;
    if (!m.elastic.empty()) mj["elastic"] = summary_elastic(m.elastic);
    if (m.bending) mj["bending"] = bending_json(*m.bending);
    if (m.adhesion) mj["adhesion"] = adhesion_json(*m.adhesion);
    const bool cg = m.model == "coarse" || m.model == "coarse-lammps";
    if (cg) {
      const coarse::Constants k = coarse::derive_constants(s);
      const double ks = k.k_s, kb = k.k_b;
      const auto cf = triangular_spring_lattice(ks);
      const double kappa_cf = triangular_dihedral_kappa(kb);
      mj["closed_form"] = {
          {"k_s_eV_per_A2", ks},
          {"k_b_eV_per_rad2", kb},
          {"C11_eV_per_A2", cf.c11},
          {"C12_eV_per_A2", cf.c12},
          {"E2D_eV_per_A2", cf.young()},
          {"E2D_N_per_m", cf.young() * kEvPerA2ToNPerM},
          {"poisson", cf.poisson_xy()},
          {"kappa_eV", kappa_cf},
          {"formulas",
           "C11 = C22 = 3 sqrt3 k_s / 2, C12 = sqrt3 k_s / 2, E2D = 4 k_s / sqrt3, "
           "nu = 1/3, kappa = sqrt3 k_b (README: Material properties)"}};
      if (!m.elastic.empty() && m.bending) {
        const auto& c = m.elastic.back().constants;
        mj["deviation_from_closed_form_relative"] = {
            {"C11", rel(c.c11, cf.c11)},
            {"C22", rel(c.c22, cf.c22)},
            {"C12", rel(c.c12, cf.c12)},
            {"E2D", rel(c.young(), cf.young())},
            {"poisson", rel(c.poisson_xy(), 1.0 / 3)},
            {"kappa", rel(m.bending->fit.kappa, kappa_cf)}};
      }
      if (m.adhesion && !m.adhesion->analysis.finite) {
        const double h = height_for_work(m.adhesion->curve, m.adhesion->analysis, work_a_closed);
        mj["adhesion"]["height_for_model_A_work_A"] = h;
        mj["adhesion"]["height_for_model_A_work_definition"] = fmt::format(
            "E(h) - E(h0) = model A's closed-form work of adhesion {:.6g} J/m^2: the height the "
            "constant force must lift the sheet to do that work",
            work_a_closed * kEvPerA2ToNPerM);
      }
    }
    if (m.model == "coarse-lammps" && native && !m.elastic.empty() && m.bending) {
      const auto& c = m.elastic.back().constants;
      const auto& cn = native->elastic.back().constants;
      double tube = 0, radius = 0;
      for (std::size_t k = 0; k < m.bending->points.size() && k < native->bending->points.size();
           ++k) {
        tube = std::max(tube, rel(m.bending->points[k].energy_per_area,
                                  native->bending->points[k].energy_per_area));
        radius =
            std::max(radius, rel(m.bending->points[k].radius, native->bending->points[k].radius));
      }
      mj["agreement_with_native_relative"] = {
          {"C11", rel(c.c11, cn.c11)},
          {"C22", rel(c.c22, cn.c22)},
          {"C12", rel(c.c12, cn.c12)},
          {"kappa", rel(m.bending->fit.kappa, native->bending->fit.kappa)},
          {"cylinder_energy_max", tube},
          {"cylinder_radius_max", radius}};
    }
    if (m.model == "A" && m.adhesion) {
      mj["adhesion"]["closed_form"] = {
          {"graphene_density_per_A2", rho},
          {"work_of_adhesion_eV_per_A2", work_a_closed},
          {"work_of_adhesion_J_per_m2", work_a_closed * kEvPerA2ToNPerM},
          {"equilibrium_height_A", std::pow(2.0, 1.0 / 6) * lj.sigma},
          {"formula", "Gamma = rho eps (1 - 4 (s/rc)^6 + 4 (s/rc)^12), h0 = 2^(1/6) sigma"}};
    }
    // derived lengths
    json d = {{"particle_radius_A", r}};
    const json* el = mj.contains("elastic") ? &mj["elastic"] : nullptr;
    const bool finite = m.adhesion && m.adhesion->analysis.finite;
    if (el && finite && r > 0) {
      d["delaminated_radius_A"] =
          delaminated_radius(r, (*el)["E2D_eV_per_A2"].get<double>(), m.adhesion->analysis.work);
    } else {
      d["delaminated_radius_A"] = nullptr;
    }
    if (m.bending && finite)
      d["elastocapillary_length_A"] =
          elastocapillary_length(m.bending->fit.kappa, m.adhesion->analysis.work);
    else
      d["elastocapillary_length_A"] = nullptr;
    d["formulas"] =
        "R = r (4 E2D / 3 Gamma)^(1/4) (E2D of the whole n-layer sheet), l = sqrt(kappa / Gamma)";
    if (!finite && m.adhesion) d["note"] = "not defined: no finite work of adhesion";
    if (!m.adhesion) d["note"] = "no adhesion curve for this model";
    if (r <= 0) d["note"] = "the scenario has no particles";
    mj["derived"] = d;
    ms[m.model] = mj;
  }
  j["models"] = ms;
  return j;
}

std::string format_table(const json& p) {
  const auto& ms = p["models"];
  std::vector<std::string> names;
  for (auto it = ms.begin(); it != ms.end(); ++it) names.push_back(it.key());
  // keep the canonical order
  std::vector<std::string> order;
  for (const auto& k : known_models())
    if (std::find(names.begin(), names.end(), k) != names.end()) order.push_back(k);
  auto get = [&](const std::string& m, std::vector<std::string> path,
                 double scale = 1) -> std::string {
    const json* j = &ms[m];
    for (const auto& k : path) {
      if (!j->is_object() || !j->contains(k)) return "-";
      j = &(*j)[k];
    }
    if (!j->is_number()) return j->is_null() ? "n/a" : "-";
    return fmt::format("{:.5g}", j->get<double>() * scale);
  };
  struct Row {
    const char* label;
    std::vector<std::string> path;
    double scale;
  };
  const std::vector<Row> rows{
      {"C11 (N/m)", {"elastic", "C11_N_per_m"}, 1},
      {"C22 (N/m)", {"elastic", "C22_N_per_m"}, 1},
      {"C12 (N/m)", {"elastic", "C12_N_per_m"}, 1},
      {"E2D (N/m)", {"elastic", "E2D_N_per_m"}, 1},
      {"E2D (eV/A^2)", {"elastic", "E2D_eV_per_A2"}, 1},
      {"Poisson nu_xy", {"elastic", "poisson_xy"}, 1},
      {"kappa (eV)", {"bending", "kappa_eV"}, 1},
      {"kappa small-R dev", {"bending", "small_radius_deviation_relative"}, 1},
      {"Gamma (J/m^2)", {"adhesion", "work_of_adhesion_J_per_m2"}, 1},
      {"h0 (A)", {"adhesion", "equilibrium_height_A"}, 1},
      {"range (A)", {"adhesion", "range_A"}, 1},
      {"h for A's Gamma (A)", {"adhesion", "height_for_model_A_work_A"}, 1},
      {"R_delam (nm)", {"derived", "delaminated_radius_A"}, 0.1},
      {"l_ec = sqrt(k/G) (A)", {"derived", "elastocapillary_length_A"}, 1},
      {"wall time (s)", {"wall_seconds"}, 1},
  };
  std::string t = fmt::format("{:<22}", "property");
  for (const auto& m : order) t += fmt::format("{:>14}", m);
  t += "\n";
  for (const auto& r : rows) {
    t += fmt::format("{:<22}", r.label);
    for (const auto& m : order) t += fmt::format("{:>14}", get(m, r.path, r.scale));
    t += "\n";
  }
  return t + format_reference_table(p);
}

namespace {

fs::path plots_script() {
  if (const char* env = std::getenv("DELAM_PROPERTIES_PLOTS"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        exe.parent_path().parent_path() / "share" / "delam" / "properties_plots.py";
    if (fs::exists(installed)) return installed;
  }
  const fs::path source = fs::path(DELAM_PROPERTIES_PYTHON_DIR) / "properties_plots.py";
  if (fs::exists(source)) return source;
  throw Error(
      "properties_plots.py not found (looked in $DELAM_PROPERTIES_PLOTS, "
      "<delam>/../share/delam/, the source tree); use --no-plots");
}

void make_plots(const fs::path& json_file, const fs::path& dir) {
  const char* py = std::getenv("DELAM_PYTHON");
  const std::vector<std::string> argv{py && *py ? py : "/usr/bin/python3", plots_script().string(),
                                      json_file.string(), dir.string()};
  std::string output;
  const ProcessResult r = run_process(argv, {}, [&](std::string_view line) {
    output.append(line);
    output.push_back('\n');
  });
  if (!r.ok()) {
    const std::string tail = output.size() > 600 ? output.substr(output.size() - 600) : output;
    throw Error(fmt::format("plotting failed ({}): {} (use --no-plots to skip figures)",
                            r.describe(), one_line(tail)));
  }
}

}  // namespace

void run_properties(const scenario::Scenario& s, const fs::path& dir,
                    const PropertiesOptions& options, std::ostream& out) {
  // An empty list ("", ",,,") would write a table of no model: a result of nothing.
  const std::string known = fmt::format("{}", fmt::join(known_models(), ", "));
  if (options.models.empty())
    throw Error(fmt::format("--models: no model named (give one or more of {})", known));
  for (const auto& m : options.models)
    if (std::find(known_models().begin(), known_models().end(), m) == known_models().end())
      throw Error(fmt::format("--models: unknown model '{}' (known: {})", m, known));
  const bool atomistic =
      std::any_of(options.models.begin(), options.models.end(), [](const std::string& m) {
        return scenario::model_by_study_name(m)->sheet == scenario::ModelSheet::atomistic;
      });
  if (atomistic && s.sheet.layers != 1)
    throw InputError(s.source.string(), 0, "sheet.layers", std::to_string(s.sheet.layers),
                     "models A and B are monolayer graphene (use --models coarse,coarse-lammps)");
  StagedDirectory staged(dir, ExistingOutput::refuse);
  const auto t0 = std::chrono::steady_clock::now();
  const auto models = compute_properties(s, options, staged.path() / "lammps", out);
  const json j = properties_json(s, models, seconds_since(t0));
  write_file_atomically(staged.path() / "properties.json", j.dump(2) + "\n");
  const std::string table = format_table(j);
  write_file_atomically(staged.path() / "table.txt", table);
  if (options.plots) make_plots(staged.path() / "properties.json", staged.path());
  write_file_atomically(staged.path() / "scenario.toml", s.text);
  staged.commit();
  out << table;
  out << fmt::format("wrote {} (properties.json, table.txt{}, lammps/) in {:.1f} s\n", dir.string(),
                     options.plots ? ", elastic.png, bending.png, adhesion.png" : "",
                     seconds_since(t0));
}

}  // namespace delam::properties
