#include "model_experiments.hpp"

#include <fmt/format.h>

#include <chrono>

#include "delam/common/error.hpp"

namespace delam::properties::detail {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// from, from + step, ... up to `to` (inclusive within 1e-9 A).
std::vector<double> range(double from, double to, double step) {
  std::vector<double> v;
  for (int k = 0;; ++k) {
    const double h = from + k * step;
    if (h > to + 1e-9) break;
    v.push_back(h);
  }
  return v;
}

/// a, then the values of b beyond a's last (so that adjoining ranges share no height).
std::vector<double> join(std::vector<double> a, const std::vector<double>& b) {
  for (double x : b)
    if (a.empty() || x > a.back() + 1e-9) a.push_back(x);
  return a;
}

/// Model A: through the well finely, then out past the cutoff (the last two beyond it: flat). A.
std::vector<double> heights_a(const scenario::Scenario& s) {
  const double sg = s.atomistic.lj.sigma, rc = s.atomistic.lj.cutoff;
  // 0.002 sigma around the minimum (2^(1/6) sigma) so that the parabola there is accurate
  const auto well =
      join(join(range(0.85 * sg, 1.06 * sg, 0.01 * sg), range(1.06 * sg, 1.2 * sg, 0.002 * sg)),
           range(1.2 * sg, 1.6 * sg, 0.01 * sg));
  return join(join(well, range(1.6 * sg, 4 * sg, 0.05 * sg)),
              join(range(4 * sg, rc, 0.5), {rc + 1, rc + 2}));
}
/// Model B: C-Si Tersoff reaches 2.51 A; the last heights are beyond it. A.
std::vector<double> heights_b() { return join(range(1.0, 3.0, 0.02), {3.25, 3.5, 4.0, 4.5}); }
/// The CG: its substrate wall (r_c) and whatever adhesion term, out to 40 A.
std::vector<double> heights_cg(const scenario::Scenario& s) {
  const double rc = s.coarse.wall_cutoff;
  return join(join(range(0.5 * rc, 1.5 * rc, 0.005 * rc), range(1.5 * rc, 3 * rc, 0.05 * rc)),
              range(3 * rc, 40.0, 0.5));
}

/// The native CG: strained cells, cylinders, the adhesion curve of its wall and adhesion term.
ModelProperties run_coarse(ExperimentContext& c) {
  const auto t0 = std::chrono::steady_clock::now();
  ModelProperties m;
  m.model = std::string("coarse");  // (moved, not a literal assigned: GCC 12 PR 105651)
  m.elastic.push_back(coarse_elastic(c.scenario, c.options));
  c.note("coarse: elastic constants", 1);
  m.bending = coarse_bending(c.scenario, c.options);
  c.note("coarse: bending (cylinders)", 1.5);
  m.adhesion = coarse_adhesion(c.scenario, heights_cg(c.scenario));
  c.note("coarse: adhesion curve", 0.5);
  m.seconds = seconds_since(t0);
  return m;
}

/// The CG's exported LAMMPS deck: the same cells and cylinders run by `lmp`.
ModelProperties run_coarse_lammps(ExperimentContext& c) {
  const auto t0 = std::chrono::steady_clock::now();
  ModelProperties m;
  m.model = std::string("coarse-lammps");  // (moved, not a literal assigned: GCC 12 PR 105651)
  m.elastic.push_back(
      coarse_lammps_elastic(c.scenario, c.options, c.work / "coarse-lammps" / "elastic"));
  c.note("coarse-lammps: elastic constants", 1);
  m.bending = coarse_lammps_bending(c.scenario, c.options, c.work / "coarse-lammps" / "bending");
  c.note("coarse-lammps: bending (cylinders)", 2);
  m.seconds = seconds_since(t0);
  m.notes.push_back("adhesion: the deck's fixes are the native terms (xval parity); not rescanned");
  return m;
}

/// Model A: the AIREBO sheet and its LJ 12-6 wall's adhesion curve.
ModelProperties run_model_a(ExperimentContext& c) {
  bool fresh = false;
  const AireboSheet& sheet = c.airebo_sheet(&fresh);
  const auto t0 = std::chrono::steady_clock::now();
  ModelProperties m;
  m.model = std::string("A");  // (moved, not a literal assigned: GCC 12 PR 105651)
  m.elastic = sheet.elastic;
  m.bending = sheet.bending;
  m.adhesion =
      model_a_adhesion(c.scenario, c.options, heights_a(c.scenario), c.work / "A" / "adhesion");
  c.note("model A: adhesion curve", 1);
  m.seconds = (fresh ? sheet.seconds : 0) + seconds_since(t0);
  return m;
}

/// Model B: the same AIREBO sheet (reported as model A's) and the C-Si Tersoff adhesion curve.
ModelProperties run_model_b(ExperimentContext& c) {
  bool fresh = false;
  const AireboSheet& sheet = c.airebo_sheet(&fresh);
  const auto t0 = std::chrono::steady_clock::now();
  ModelProperties m;
  m.model = std::string("B");  // (moved, not a literal assigned: GCC 12 PR 105651)
  m.sheet_from = std::string("A");
  m.elastic = sheet.elastic;
  m.bending = sheet.bending;
  m.adhesion = model_b_adhesion(c.scenario, c.options, heights_b(), c.work / "B" / "adhesion");
  c.note("model B: adhesion curve", 8);
  m.seconds = (fresh ? sheet.seconds : 0) + seconds_since(t0);
  m.notes.push_back("elastic constants and bending are model A's: the same AIREBO sheet");
  return m;
}

// progress units measured here: CG ~1 per experiment, AIREBO cells / tubes ~1.5, model B's slab
// and four registries ~8
constexpr PropertiesModelRow kPropertiesModels[] = {
    {"coarse", [](const ExperimentOptions&) { return 3.0; }, false, run_coarse},
    {"coarse-lammps", [](const ExperimentOptions&) { return 3.0; }, false, run_coarse_lammps},
    {"A", [](const ExperimentOptions&) { return 1.0; }, true, run_model_a},
    {"B", [](const ExperimentOptions&) { return 8.0; }, true, run_model_b},
};

}  // namespace

const AireboSheet& ExperimentContext::airebo_sheet(bool* fresh) {
  if (fresh) *fresh = !sheet_;
  if (sheet_) return *sheet_;
  if (scenario.sheet.layers != 1)
    throw Error(fmt::format("{}: sheet.layers = {}: the atomistic models are monolayer graphene",
                            scenario.source.string(), scenario.sheet.layers));
  const auto t0 = std::chrono::steady_clock::now();
  AireboSheet sheet;
  AireboReference ref;
  for (std::size_t k = 0; k < options.airebo_cells.size(); ++k) {
    AireboReference r;
    const auto& cells = options.airebo_cells[k];
    sheet.elastic.push_back(airebo_elastic(
        scenario, options, cells, work / "airebo" / fmt::format("elastic-{}x{}", cells[0], cells[1]),
        &r));
    if (k == 0) ref = r;
    note(fmt::format("AIREBO: elastic constants, {} x {} cells", cells[0], cells[1]), 1.5);
  }
  sheet.bending = airebo_bending(scenario, options, ref, work / "airebo" / "nanotubes");
  note("AIREBO: nanotubes", 1.5);
  sheet.seconds = seconds_since(t0);
  sheet_ = std::move(sheet);
  return *sheet_;
}

double airebo_sheet_cost(const ExperimentOptions& o) {
  return 1.5 * (static_cast<double>(o.airebo_cells.size()) + 1);
}

std::span<const PropertiesModelRow> properties_models() { return kPropertiesModels; }

}  // namespace delam::properties::detail
