#pragma once
// Literature reference values for the material properties every model measures (issue 26): one
// typed registry, read by `delam properties`' table.txt and the study report's property section,
// so that a report shows beside each model's own value what graphene measures and where a model
// is far from it.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace delam::properties {

/// How a monolayer reference value carries over to an n-layer sheet.
enum class LayerScaling {
  linear,          ///< x n (E2D: the paper's k_s = n k_s*)
  cubic,           ///< x n^3 (kappa: the paper's thin-plate k_b = n^3 k_b*; an upper bound for real
                   ///< multilayers, whose layers shear)
  koenig_adhesion  ///< Koenig et al. 2011: 0.45 +- 0.02 J/m^2 for n = 1, 0.31 +- 0.03 for n = 2-5
};

/// One literature value. `value`, `low`, `high` are the monolayer's, in `unit`, which is the unit
/// of properties.json's models.<model>.<section>.<key>.
struct ReferenceValue {
  std::string_view property;  ///< row label, e.g. "E2D (N/m)"
  std::string_view section;   ///< properties.json section: "elastic", "bending", "adhesion"
  std::string_view key;       ///< key in that section, e.g. "E2D_N_per_m"
  std::string_view unit;      ///< "N/m", "eV", "J/m^2"
  double value, low, high;    ///< monolayer value and its range
  LayerScaling scaling;
  std::string_view citation;  ///< short citation
};

/// A model is "far" from a reference when its value is outside [ref / kFarFactor, ref *
/// kFarFactor].
inline constexpr double kFarFactor = 2.0;

/// The registry: graphene E2D (Lee et al. 2008), bending rigidity kappa (Fasolino et al. 2007,
/// Wei et al. 2013), graphene-SiO2 work of adhesion (Koenig et al. 2011).
const std::vector<ReferenceValue>& reference_values();

/// A reference carried to an n-layer sheet (n >= 1): value, low, high in the reference's unit.
struct ScaledReference {
  double value = 0, low = 0, high = 0;
  std::string note;  ///< the scaling used, e.g. "x 5 (n layers)"
};
ScaledReference reference_for(const ReferenceValue& r, int layers);

/// One model's value against one reference. ratio = model / reference value; within: low <= model
/// <= high; far: ratio outside [1/kFarFactor, kFarFactor]. `verdict` is "within", "outside
/// (x1.23)" or "far (x7.8)"; "not measured" / "n/a" when the model has no value (far false).
struct ReferenceComparison {
  std::string model;
  bool measured = false;
  double model_value = 0, ratio = 0;
  bool within = false, far = false;
  std::string verdict;
};
ReferenceComparison compare_to_reference(const ReferenceValue& r, int layers,
                                         const std::string& model, const nlohmann::json* value);

/// One row per reference: the scaled reference and every model's comparison, from properties.json
/// (format delam-properties 1; sheet_layers, 1 when absent). Models in canonical order.
struct ReferenceRow {
  const ReferenceValue* reference = nullptr;
  ScaledReference scaled;
  std::vector<ReferenceComparison> models;
};
std::vector<ReferenceRow> reference_rows(const nlohmann::json& properties);

/// The plain-text block appended to table.txt: one line per reference and model.
std::string format_reference_table(const nlohmann::json& properties);

}  // namespace delam::properties
