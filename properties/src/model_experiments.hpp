#pragma once
// The registry of `delam properties`: one row per model it measures, naming that model's virtual
// experiments, their progress cost and whether they need the AIREBO sheet (measured once per run
// and shared by models A and B). compute_properties walks the rows; adding a model is a row and
// its run function here, nothing in properties.cpp.
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "delam/properties/experiments.hpp"
#include "delam/properties/properties.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::properties::detail {

/// The AIREBO sheet's elastic constants (one per cell size of ExperimentOptions::airebo_cells)
/// and its nanotube bending rigidity: the same graphene on models A and B (the substrate enters
/// neither), so one run measures them once.
struct AireboSheet {
  std::vector<ElasticExperiment> elastic;
  BendingExperiment bending;
  double seconds = 0;  ///< wall time of these experiments
};

/// What a row's run function is given: the scenario, the experiment settings, the LAMMPS work
/// directory (files under work/<model>/...), a progress callback (`note(what, cost)` once per
/// experiment, cost in the units of PropertiesModelRow::cost) and the shared AIREBO sheet.
class ExperimentContext {
 public:
  ExperimentContext(const scenario::Scenario& s, const ExperimentOptions& o,
                    std::filesystem::path work_dir,
                    std::function<void(const std::string&, double)> progress)
      : scenario(s), options(o), work(std::move(work_dir)), note(std::move(progress)) {}

  const scenario::Scenario& scenario;
  const ExperimentOptions& options;
  const std::filesystem::path work;
  const std::function<void(const std::string&, double)> note;

  /// The AIREBO sheet, measured on the first call (under work/airebo/) and returned from then
  /// on; `fresh` is set when this call measured it. Throws delam::Error when sheet.layers != 1.
  const AireboSheet& airebo_sheet(bool* fresh = nullptr);

 private:
  std::optional<AireboSheet> sheet_;
};

/// One model `delam properties --models` can measure.
struct PropertiesModelRow {
  std::string_view name;  ///< its --models name (scenario::kModels' study_name)
  /// progress units of its own experiments (the CG elastic constants ~1), for the ETA
  double (*cost)(const ExperimentOptions& o);
  bool airebo_sheet;  ///< its experiments include the shared AIREBO sheet
  ModelProperties (*run)(ExperimentContext& context);
};

/// Progress units of the shared AIREBO sheet: 1.5 per elastic cell and 1.5 for the nanotubes.
double airebo_sheet_cost(const ExperimentOptions& o);

/// Every row, in the order of properties.json and of the printed table.
std::span<const PropertiesModelRow> properties_models();

}  // namespace delam::properties::detail
