// `delam calibrate`: the CG's k_stretch, k_bend and lj adhesion wall matched to model A or B.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "delam/coarse/constants.hpp"
#include "delam/coarse/terms/external.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/version.hpp"
#include "delam/properties/properties.hpp"

namespace delam::properties {
namespace fs = std::filesystem;
using nlohmann::json;

void lj_parameters_for(double work, double height, double cutoff, double particle_area,
                       Calibration& c) {
  c.lj_sigma = height / std::pow(2.0, 1.0 / 6);
  c.lj_cutoff = cutoff;
  c.lj_epsilon = work * particle_area / lj126_wall_depth(1.0, c.lj_sigma, cutoff);
}

namespace {

double number(const json& j, std::initializer_list<const char*> path, const std::string& file) {
  const json* p = &j;
  std::string key;
  for (const char* k : path) {
    key += key.empty() ? k : std::string(".") + k;
    if (!p->is_object() || !p->contains(k) || (*p)[k].is_null())
      throw InputError(file, 0, key, "(missing)", "the properties file lacks this value");
    p = &(*p)[k];
  }
  if (!p->is_number()) throw InputError(file, 0, key, p->dump(), "not a number");
  return p->get<double>();
}

/// A target property the calibration divides by or solves for: finite and in (lo, hi] (its
/// unit in `unit`), else delam::InputError naming the key and value. A zero E2D or kappa gave
/// k_stretch = nan; a zero equilibrium height an endless root search.
double target_number(const json& j, std::initializer_list<const char*> path,
                     const std::string& file, double lo, double hi, std::string_view unit) {
  const double v = number(j, path, file);
  if (!std::isfinite(v) || !(v > lo) || v > hi) {
    std::string key;
    for (const char* k : path) key += key.empty() ? k : std::string(".") + k;
    throw InputError(file, 0, key, fmt::format("{}", v),
                     fmt::format("a calibration target must be a finite number above {:g} and at "
                                 "most {:g} {}",
                                 lo, hi, unit));
  }
  return v;
}

/// The CG curve the calibrated [coarse] model gives (closed form until the lj term is in
/// coarse/): per particle the shifted lj wall plus the harmonic substrate wall, per area.
AdhesionAnalysis calibrated_cg_adhesion(const scenario::Scenario& s, const Calibration& c) {
  const double ap = coarse_particle_area(s);
  std::vector<AdhesionPoint> curve;
  const coarse::Constants k = coarse::derive_constants(s);
  const coarse::SubstrateWall substrate{k.wall_epsilon, k.wall_cutoff};
  for (double h = 0.5 * c.lj_sigma; h <= c.lj_cutoff + 2.0 + 1e-9; h += 0.001 * c.lj_sigma) {
    const double wall = coarse::evaluate(substrate, h).energy;
    curve.push_back({h, (lj126_wall(h, c.lj_epsilon, c.lj_sigma, c.lj_cutoff) + wall) / ap});
  }
  return analyse_adhesion(curve);
}

}  // namespace

std::string calibrated_scenario_toml(const std::string& text, const std::string& origin,
                                     const Calibration& c) {
  toml::table t;
  try {
    t = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw InputError(origin, static_cast<int>(e.source().begin.line), one_line(e.what()));
  }
  if (auto* name = t["name"].as_string())
    t.insert_or_assign("name", name->get() + "-calibrated-" + c.target);
  if (!t["coarse"].is_table()) t.insert_or_assign("coarse", toml::table{});
  toml::table& co = *t["coarse"].as_table();
  co.insert_or_assign("k_stretch", c.k_stretch);
  co.insert_or_assign("k_bend", c.k_bend);
  co.insert_or_assign("adhesion", "lj");
  co.insert_or_assign("adhesion_lj_epsilon", c.lj_epsilon);
  co.insert_or_assign("adhesion_lj_sigma", c.lj_sigma);
  co.insert_or_assign("adhesion_lj_cutoff", c.lj_cutoff);
  if (c.approach_force > 0) co.insert_or_assign("approach_force", c.approach_force);
  std::ostringstream out;
  out << fmt::format(
      "# Calibrated by delam {} (delam calibrate --to {}) from {}.\n"
      "# [coarse] k_stretch, k_bend and the lj adhesion wall reproduce model {}'s measured\n"
      "#   E2D = {:.6g} eV/A^2, kappa = {:.6g} eV, work of adhesion = {:.6g} J/m^2 (h0 = {:.4g} "
      "A).\n"
      "# Not matched:\n",
      version(), c.target, origin, c.target, c.target_e2d, c.target_kappa,
      c.target_work * kEvPerA2ToNPerM, c.target_height);
  for (const auto& u : c.unmatched) out << "#   " << u << "\n";
  out << "\n" << t << "\n";
  return out.str();
}

Calibration calibrate(const scenario::Scenario& input, const std::string& target,
                      const fs::path& out, const std::optional<fs::path>& properties_file,
                      const PropertiesOptions& options, std::ostream& log) {
  // The keys written are [coarse]'s values at coarsening = 1 (docs/coarsening.md): calibrate the
  // c = 1 model; the written file keeps the input's coarsening, which scales them.
  scenario::Scenario s = input;
  s.coarse.coarsening = 1;
  if (target != "A" && target != "B")
    throw Error(fmt::format("--to {}: the target must be A or B", target));
  if (fs::exists(out))
    throw Error(
        fmt::format("{}: exists; delam never overwrites a file (choose another -o)", out.string()));
  Calibration c;
  c.target = target;
  const int n = s.sheet.layers;
  // ---- the target's properties ----
  json p;
  std::string source;
  if (properties_file) {
    source = properties_file->string();
    const std::string text = read_input_file(*properties_file, "properties file", kMaxJsonBytes);
    try {
      p = json::parse(text);
    } catch (const json::exception& e) {
      throw InputError(source, 0, one_line(e.what()));
    }
    if (p.value("format", "") != "delam-properties" || p.value("version", 0) != 1)
      throw InputError(source, 0, "format", p.value("format", "?"),
                       "not a delam-properties version 1 file");
  } else {
    PropertiesOptions o = options;
    o.models = {target};
    const fs::path work = fs::temp_directory_path() /
                          fmt::format("delam-calibrate-{}-{}", target,
                                      std::chrono::steady_clock::now().time_since_epoch().count());
    log << fmt::format("measuring model {} (LAMMPS files in {}, removed afterwards)\n", target,
                       work.string());
    struct RemoveWork {
      fs::path dir;
      ~RemoveWork() {
        std::error_code ec;
        fs::remove_all(dir, ec);
      }
    } remove_work{work};
    const auto models = compute_properties(s, o, work, log);
    p = properties_json(s, models, 0);
    source = fmt::format("model {} measured now", target);
  }
  const json& m = p["models"].contains(target) ? p["models"][target] : json();
  if (m.is_null())
    throw InputError(source, 0, "models." + target, "(missing)", "no results for the target model");
  // Physical bounds, far outside any sheet's values (graphene: E2D ~21 eV/A^2, kappa ~1.4 eV,
  // Gamma ~0.02 eV/A^2, h0 ~3.4 A).
  c.target_e2d = target_number(m, {"elastic", "E2D_eV_per_A2"}, source, 0, 1e3, "eV/A^2");
  c.target_poisson = number(m, {"elastic", "poisson_xy"}, source);
  if (!std::isfinite(c.target_poisson) || !(c.target_poisson > -1) || !(c.target_poisson < 1))
    throw InputError(source, 0, "elastic.poisson_xy", fmt::format("{}", c.target_poisson),
                     "a 2D Poisson ratio lies in (-1, 1)");
  c.target_kappa = target_number(m, {"bending", "kappa_eV"}, source, 0, 1e4, "eV");
  c.target_work =
      target_number(m, {"adhesion", "work_of_adhesion_eV_per_A2"}, source, 0, 10, "eV/A^2");
  c.target_height = target_number(m, {"adhesion", "equilibrium_height_A"}, source, 0.1, 100, "A");
  const double target_range = target_number(m, {"adhesion", "range_A"}, source, 0, 1e3, "A");
  const double target_c11 =
      target_number(m, {"elastic", "C11_eV_per_A2"}, source, 0, 1e4, "eV/A^2");

  // ---- closed forms, then one correction by the measured CG values ----
  // per-layer values (the CG's k_s = n k_stretch, k_b = n^3 k_bend): the n-layer CG sheet then
  // has n x the monolayer's E2D and n^3 x its kappa (the paper's scaling); c.e2d and c.kappa
  // below are per layer likewise.
  const double per_layer_e2d = n, per_layer_kappa = double(n) * n * n;
  c.k_stretch = std::sqrt(3.0) * c.target_e2d / 4.0;
  c.k_bend = c.target_kappa / std::sqrt(3.0);
  scenario::Scenario cal = s;
  const ExperimentOptions& eo = options.experiments;
  ElasticExperiment el;
  BendingExperiment be;
  for (int pass = 0; pass < 2; ++pass) {
    cal.coarse.k_stretch = c.k_stretch;
    cal.coarse.k_bend = c.k_bend;
    el = coarse_elastic(cal, eo);
    be = coarse_bending(cal, eo);
    c.e2d = el.constants.young() / per_layer_e2d;
    c.kappa = be.fit.kappa / per_layer_kappa;
    c.poisson = el.constants.poisson_xy();
    const bool ok =
        std::abs(c.e2d / c.target_e2d - 1) < 1e-3 && std::abs(c.kappa / c.target_kappa - 1) < 1e-3;
    if (ok) break;
    c.k_stretch *= c.target_e2d / c.e2d;
    c.k_bend *= c.target_kappa / c.kappa;
  }
  // ---- the lj wall: same depth per area and equilibrium height as the target ----
  const double cutoff =
      target == "A" ? s.atomistic.lj.cutoff : 2.5 * c.target_height / std::pow(2.0, 1.0 / 6);
  lj_parameters_for(c.target_work, c.target_height, cutoff, coarse_particle_area(s), c);
  const AdhesionAnalysis ad = calibrated_cg_adhesion(s, c);
  c.work = ad.work;
  // ---- the approach stage: the lj wall does not reach a sheet that starts above the particles
  // (model A has the same problem and pushes each atom not yet in contact with press_force); the
  // CG gets the same push per area, press_force x the C atoms per particle, until its criterion.
  c.approach_force = s.atomistic.protocol.press_force * scenario::lj_carbons_per_particle(s);

  // ---- what cannot be matched ----
  c.unmatched.push_back(fmt::format(
      "Poisson ratio: the triangular spring lattice has nu = 1/3 (measured {:.6f}), model {} "
      "{:.4f}; with E2D matched, C11 = {:.4g} eV/A^2 against the target's {:.4g} ({:+.1f} %)",
      c.poisson, target, c.target_poisson, el.constants.c11, target_c11,
      100 * (el.constants.c11 / target_c11 - 1)));
  c.unmatched.push_back(fmt::format(
      "adhesion range (E back to Gamma/10): the calibrated 12-6 wall {:.3f} A, model {} {:.3f} A; "
      "equilibrium height {:.4f} A (target {:.4f} A)",
      ad.range, target, target_range, ad.equilibrium_height, c.target_height));
  if (target == "B")
    c.unmatched.push_back(
        "model B's C-Si Tersoff contact is short-ranged and covalent; a 12-6 wall with the same "
        "depth and minimum (cutoff 2.5 sigma) is only a stand-in for it");
  if (n > 1)
    c.unmatched.push_back(fmt::format(
        "layers = {}: matched per layer (the CG sheet has {} x the monolayer's E2D and {} x its "
        "kappa, the paper's scaling); the lj wall is the monolayer's",
        n, n, n * n * n));
  write_file_atomically(out, calibrated_scenario_toml(s.text, s.source.string(), c));
  log << fmt::format(
      "calibrated to model {} ({}):\n"
      "  k_stretch = {:.8g} eV/A^2, k_bend = {:.8g} eV/rad^2\n"
      "  adhesion = \"lj\": epsilon = {:.8g} eV per CG particle, sigma = {:.8g} A, cutoff = {:.6g} "
      "A\n"
      "  verified by the CG experiments: E2D {:.6g} eV/A^2 (target {:.6g}, {:+.2e}), kappa {:.6g} "
      "eV "
      "(target {:.6g}, {:+.2e})\n"
      "  work of adhesion (closed form until the lj term is in coarse/): {:.6g} J/m^2 (target "
      "{:.6g}, {:+.2e})\n"
      "  approach_force = {:.6g} eV/A per CG particle (press_force x C atoms per particle; 0: "
      "none)\n",
      target, source, c.k_stretch, c.k_bend, c.lj_epsilon, c.lj_sigma, c.lj_cutoff, c.e2d,
      c.target_e2d, c.e2d / c.target_e2d - 1, c.kappa, c.target_kappa, c.kappa / c.target_kappa - 1,
      c.work * kEvPerA2ToNPerM, c.target_work * kEvPerA2ToNPerM, c.work / c.target_work - 1,
      c.approach_force);
  log << "  not matched:\n";
  for (const auto& u : c.unmatched) log << "    " << u << "\n";
  log << fmt::format("wrote {}\n", out.string());
  return c;
}

}  // namespace delam::properties
