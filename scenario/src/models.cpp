#include "delam/scenario/models.hpp"

#include <algorithm>

#include "delam/scenario/lattice.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::scenario {

namespace {

/// Graphene: (3 sqrt(3) / 4) a_cc^2 per atom with a_cc = 1.42 A (compare's
/// kGrapheneAreaPerAtom_A2).
constexpr double kGrapheneAreaPerAtom_A2 = 2.6193;

std::string joined(bool run_ids) {
  std::string s;
  for (const ModelInfo& m : models()) {
    const std::string_view name = run_ids ? m.run_id : m.study_name;
    if (name.empty()) continue;
    if (!s.empty()) s += ", ";
    s += name;
  }
  return s;
}

}  // namespace

const ModelInfo* model_by_study_name(std::string_view name) {
  for (const ModelInfo& m : models())
    if (m.study_name == name) return &m;
  return nullptr;
}

const ModelInfo* model_by_run_id(std::string_view id) {
  if (id.empty()) return nullptr;
  for (const ModelInfo& m : models())
    if (!m.run_id.empty() && (m.run_id == id || m.alias == id)) return &m;
  return nullptr;
}

std::string study_model_names() { return joined(false); }
std::string run_model_ids() { return joined(true); }

double model_work(const ModelInfo& model, const Scenario& s) {
  switch (model.cost) {
    case CostBasis::cg_particles:
      return static_cast<double>(coarse_lattice(s).count()) *
             static_cast<double>(s.coarse.max_steps);
    case CostBasis::scalar_sites:
      return static_cast<double>(scalar_lattice(s).count()) *
             static_cast<double>(s.scalar.max_iterations);
    case CostBasis::sheet_atoms: {
      const Vec2 size = s.sheet.size_A();
      const double atoms = size.x * size.y / kGrapheneAreaPerAtom_A2 * s.sheet.layers;
      const auto& p = s.atomistic.protocol;
      return atoms * static_cast<double>(p.contact_max_steps + p.relax_max_steps);
    }
    case CostBasis::none:
      break;
  }
  return 0;
}

double model_seconds_estimate(const ModelInfo& model, const Scenario& s, int cores) {
  if (model.rate_per_s <= 0) return 0;
  return model_work(model, s) / (model.rate_per_s * std::max(1, cores));
}

}  // namespace delam::scenario
