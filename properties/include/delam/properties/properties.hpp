#pragma once
// `delam properties` and `delam calibrate`: material properties of every model by the same
// virtual experiments (README "Material properties"), written as properties.json (units in every
// key), a printed table and one PNG per curve; and the CG parameters matched to model A or B.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "delam/properties/experiments.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::properties {

/// Everything measured on one model. "B" shares model A's sheet (the substrate does not enter
/// the elastic constants or the bending rigidity): its elastic and bending are A's.
struct ModelProperties {
  std::string model;                       ///< "coarse", "coarse-lammps", "A", "B"
  std::vector<ElasticExperiment> elastic;  ///< one per cell (AIREBO: two sizes; the last is used)
  std::optional<BendingExperiment> bending;
  std::optional<AdhesionExperiment> adhesion;
  std::string sheet_from;  ///< "A" when the sheet results are model A's
  double seconds = 0;      ///< wall time of this model's experiments
  std::vector<std::string> notes;
};

/// Names accepted by --models: the model registry's entries with in_properties
/// (scenario::kModels), in its order.
const std::vector<std::string>& known_models();

/// The models compute_properties has experiments for: the rows of its registry
/// (properties/src/model_experiments.cpp), in their order; equal to known_models() (a unit test).
std::vector<std::string> models_with_experiments();

struct PropertiesOptions {
  std::vector<std::string> models = known_models();  ///< default: every model it measures
  ExperimentOptions experiments;
  bool plots = true;
  bool quiet = false;
};

/// Run the experiments of the requested models. LAMMPS files go under work_dir/<model>/...
std::vector<ModelProperties> compute_properties(const scenario::Scenario& s,
                                                const PropertiesOptions& options,
                                                const std::filesystem::path& work_dir,
                                                std::ostream& log);

/// properties.json: format "delam-properties" version 1.
nlohmann::json properties_json(const scenario::Scenario& s,
                               const std::vector<ModelProperties>& models, double seconds);

/// The table printed by `delam properties` (one column per model).
std::string format_table(const nlohmann::json& properties);

/// `delam properties SCENARIO -o DIR`: refuses an existing non-empty DIR before any work, builds
/// DIR.partial (properties.json, table.txt, PNGs, the LAMMPS decks under lammps/) and renames it.
void run_properties(const scenario::Scenario& s, const std::filesystem::path& dir,
                    const PropertiesOptions& options, std::ostream& out);

// ---- calibrate ----------------------------------------------------------------------------

/// The CG parameters that reproduce a target's E2D, kappa and work of adhesion.
struct Calibration {
  std::string target;  ///< "A" / "B"
  double target_e2d = 0, target_kappa = 0, target_work = 0,
         target_height = 0;  ///< eV/A^2, eV, eV/A^2, A
  double target_poisson = 0;
  double k_stretch = 0, k_bend = 0;  ///< per-layer values for [coarse], eV/A^2 and eV/rad^2
  double lj_epsilon = 0, lj_sigma = 0, lj_cutoff = 0;  ///< per CG particle: eV, A, A
  /// [coarse] approach_force, eV/A per CG particle: the target's approach drive
  /// ([atomistic.protocol] press_force per C atom) x the C atoms per particle (0: none)
  double approach_force = 0;
  // verification: the properties computation run on the calibrated scenario
  double e2d = 0, kappa = 0, work = 0, poisson = 0;  ///< per layer (E2D / n, kappa / n^3)
  std::vector<std::string> unmatched;                ///< what the CG cannot match, with the numbers
};

/// The lj wall parameters of a CG particle for a target work of adhesion (eV/A^2) and
/// equilibrium height (A): sigma = h0 / 2^(1/6), cutoff `cutoff` (A), and
/// epsilon = Gamma A_p / (1 - 4 (s/rc)^6 + 4 (s/rc)^12) (A_p = sqrt(3)/2 a^2), so that the
/// shifted 12-6 wall's depth per area equals Gamma.
void lj_parameters_for(double work, double height, double cutoff, double particle_area,
                       Calibration& c);

/// Compute the target's properties (or read them from `properties_json` when given), solve for
/// the CG parameters, verify by the CG experiments on the result, and write the calibrated
/// scenario (the input with [coarse] k_stretch, k_bend, adhesion = "lj" and its parameters) to
/// `out` atomically. Refuses an existing `out`.
Calibration calibrate(const scenario::Scenario& s, const std::string& target,
                      const std::filesystem::path& out,
                      const std::optional<std::filesystem::path>& properties_json,
                      const PropertiesOptions& options, std::ostream& log);

/// The calibrated scenario text: `source_text` (TOML) with its [coarse] table updated.
std::string calibrated_scenario_toml(const std::string& source_text, const std::string& origin,
                                     const Calibration& c);

}  // namespace delam::properties
