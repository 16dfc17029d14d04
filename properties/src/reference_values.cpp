#include "delam/properties/reference_values.hpp"

#include <fmt/format.h>

#include <cmath>

#include "delam/properties/properties.hpp"

namespace delam::properties {

using nlohmann::json;

const std::vector<ReferenceValue>& reference_values() {
  static const std::vector<ReferenceValue> table{
      {"E2D (N/m)", "elastic", "E2D_N_per_m", "N/m", 340, 290, 390, LayerScaling::linear,
       "Lee, Wei, Kysar, Hone, Science 321, 385 (2008): AFM nanoindentation, 340 +- 50 N/m"},
      {"bending rigidity kappa (eV)", "bending", "kappa_eV", "eV", 1.4, 1.2, 1.5,
       LayerScaling::cubic,
       "Fasolino, Los, Katsnelson, Nat. Mater. 6, 858 (2007) (cited by the paper); Wei et al., "
       "Nano Lett. 13, 26 (2013): 1.44 eV (DFT); range 1.2-1.5 eV"},
      {"work of adhesion Gamma on SiO2 (J/m^2)", "adhesion", "work_of_adhesion_J_per_m2", "J/m^2",
       0.45, 0.43, 0.47, LayerScaling::koenig_adhesion,
       "Koenig, Boddeti, Dunn, Bunch, Nat. Nanotech. 6, 543 (2011) (cited by the paper): "
       "0.45 +- 0.02 J/m^2 monolayer, 0.31 +- 0.03 J/m^2 for 2-5 layers"},
  };
  return table;
}

ScaledReference reference_for(const ReferenceValue& r, int layers) {
  const int n = layers < 1 ? 1 : layers;
  switch (r.scaling) {
    case LayerScaling::linear:
      return {r.value * n, r.low * n, r.high * n,
              n == 1 ? "monolayer" : fmt::format("monolayer x {} (n layers)", n)};
    case LayerScaling::cubic: {
      const double f = double(n) * n * n;
      return {r.value * f, r.low * f, r.high * f,
              n == 1 ? "monolayer"
                     : fmt::format("monolayer x {}^3 (thin plate, as the paper's k_b = n^3 k_b*; "
                                   "an upper bound for sheared multilayers)",
                                   n)};
    }
    case LayerScaling::koenig_adhesion:
      if (n == 1) return {r.value, r.low, r.high, "monolayer"};
      return {0.31, 0.28, 0.34,
              n <= 5 ? "2-5 layers (Koenig 2011)"
                     : fmt::format("2-5 layers (Koenig 2011), used for n = {}: not measured", n)};
  }
  return {};
}

ReferenceComparison compare_to_reference(const ReferenceValue& r, int layers,
                                         const std::string& model, const json* value) {
  ReferenceComparison c;
  c.model = model;
  if (!value || !value->is_number()) {
    c.verdict = value && value->is_null() ? "n/a" : "not measured";
    return c;
  }
  const ScaledReference s = reference_for(r, layers);
  c.measured = true;
  c.model_value = value->get<double>();
  c.ratio = c.model_value / s.value;
  c.within = c.model_value >= s.low && c.model_value <= s.high;
  c.far = !(c.ratio >= 1 / kFarFactor && c.ratio <= kFarFactor);
  c.verdict = c.within ? "within" : fmt::format("{} (x{:.3g})", c.far ? "far" : "outside", c.ratio);
  return c;
}

std::vector<ReferenceRow> reference_rows(const json& p) {
  std::vector<ReferenceRow> rows;
  if (!p.is_object() || !p.contains("models") || !p["models"].is_object()) return rows;
  const json& ms = p["models"];
  const int layers = p.value("sheet_layers", 1);
  for (const ReferenceValue& r : reference_values()) {
    ReferenceRow row{&r, reference_for(r, layers), {}};
    for (const std::string& m : known_models()) {
      if (!ms.contains(m)) continue;
      const json& mj = ms[m];
      const json* v = nullptr;
      const std::string sec(r.section), key(r.key);
      if (mj.contains(sec) && mj[sec].is_object() && mj[sec].contains(key)) v = &mj[sec][key];
      row.models.push_back(compare_to_reference(r, layers, m, v));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string format_reference_table(const json& p) {
  std::string t = fmt::format(
      "\nliterature reference values (far: model / reference outside [1/{0}, {0}]):\n", kFarFactor);
  for (const ReferenceRow& row : reference_rows(p)) {
    t += fmt::format("{}: {:.4g} ({:.4g}-{:.4g}) {}, {}; {}\n", row.reference->property,
                     row.scaled.value, row.scaled.low, row.scaled.high, row.reference->unit,
                     row.scaled.note, row.reference->citation);
    for (const ReferenceComparison& c : row.models)
      t += c.measured ? fmt::format("  {:<14}{:>12.5g}  {}\n", c.model, c.model_value, c.verdict)
                      : fmt::format("  {:<14}{:>12}  {}\n", c.model, "-", c.verdict);
  }
  return t;
}

}  // namespace delam::properties
