#pragma once
// Study files (TOML, schema 1, see README "Studies"): one or more groups, each a base scenario
// (a path relative to the study file, or an inline table) with axes over scenario keys (crossed
// or zipped) and the models every case runs; comparisons between models within a case or
// between cases along an axis; tolerances; which comparisons must pass. read_study() expands
// everything into cases whose scenarios are complete TOML texts, each validated by the scenario
// reader, so that a bad study is refused before any work.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace delam::study {

inline constexpr int kStudySchema = 1;
/// The most cases one study file may expand into (all groups together), checked before any case
/// is expanded: every case is a scenario text checked by the scenario reader (~1 ms each).
inline constexpr std::uint64_t kMaxStudyCases = 10000;

// The models a case can run, their names and what they need: the model registry,
// delam/scenario/models.hpp (scenario::kModels); their steps: study/src/model_steps.cpp.

/// How a coarse run is integrated in a study (`delam coarse run --integrator`).
struct RunSettings {
  std::string coarse_integrator = "damped";
};

/// The `[properties]` table: which models `delam properties` measures for a case that lists the
/// "properties" model. Empty: the case's own models that `delam properties` knows (coarse,
/// coarse-lammps, A, B).
struct PropertiesSettings {
  std::vector<std::string> models;
};

/// Options of every `delam measure` / `delam compare` of the study.
struct MeasureSettings {
  std::optional<double> grid_spacing_A;
  std::optional<double> z_conformed_A;
};

struct AxisSetting {
  std::string key;    ///< scenario key path, e.g. "particles[1].center_nm"
  std::string label;  ///< label of the value in case names, e.g. "open", "layers2"
  std::string value;  ///< the value as TOML text, e.g. "\"open\"", "[10.0, 0.0]"
};

struct Case {
  std::string name;   ///< "<group>-<label>-<label>" (or the labels alone for one unnamed group)
  std::string group;  ///< group name ("" for a study without [[group]])
  std::vector<AxisSetting> axes;
  std::vector<std::string> models;  ///< in study order
  std::string scenario_text;        ///< the case's complete scenario (TOML)
  /// Per model, the scenario text its run uses: the case's, or a variant with
  /// atomistic.model set to the model's letter.
  std::map<std::string, std::string> model_scenarios;
  std::filesystem::path base_scenario;  ///< the group's scenario file (empty when inline)
  /// For a case running "properties": the `delam properties --models` list, and its material
  /// key: the scenario inputs those models read (sheet.layers, [coarse], the first particle's
  /// diameter; [atomistic] without `model` when A or B is measured) as TOML text. Cases with one
  /// key share one properties run (the first such case runs it).
  std::vector<std::string> properties_models;
  std::string material_key;
  std::string properties_run_by;  ///< the case whose properties step this case shares
};

struct RunRef {
  std::string case_name, model;
  std::string id() const { return case_name + "/" + model; }
};

struct Comparison {
  std::string id;    ///< unique: "<rule>" or "<rule>.<case>" (or "<rule>.<other case>")
  std::string rule;  ///< the [[comparison]] name
  RunRef reference, other;
  bool across_cases = false;
  std::string axis;  ///< across_cases: the axis whose value differs
  bool required = true;
  std::string reason;                   ///< why not required (required = false)
  std::vector<std::string> tolerances;  ///< "table.key=value" overrides for `delam compare --tol`
  std::filesystem::path tolerances_file;
  int line = 0;  ///< of the [[comparison]] table in the study file
};

struct Study {
  int schema = kStudySchema;
  std::string name, description;
  std::string size = "smoke";  ///< "smoke" | "medium" | "paper"
  bool cluster_sized = false;  ///< too large for one machine: use `delam study emit-slurm`
  RunSettings run;
  MeasureSettings measure;
  PropertiesSettings properties;
  std::vector<Case> cases;
  std::vector<Comparison> comparisons;
  std::filesystem::path file;
  std::string text;
  /// Every file the study reads besides itself (base scenarios, tolerance files), absolute.
  std::vector<std::filesystem::path> inputs;

  const Case* find_case(const std::string& name) const;
};

/// Read, expand and validate a study file. Throws delam::InputError "FILE:LINE: KEY = VALUE: why"
/// for syntax errors, unknown keys, axes over keys the scenario schema does not have, values the
/// scenario reader refuses, unknown models and models that cannot run a case.
Study read_study(const std::filesystem::path& file);
/// The same from text; `origin` names it in messages, relative paths are resolved against `dir`.
Study parse_study(const std::string& text, const std::string& origin,
                  const std::filesystem::path& dir);

/// The built-in smoke validation study (inputs/studies/smoke-validation.toml), found next to the
/// binary (../share/delam/studies) or in the source tree.
std::filesystem::path default_validation_study();

}  // namespace delam::study
