#pragma once
// The study's part of the model registry (scenario::kModels holds the rest): how a case becomes
// a model's steps. Internal to delam::study (runner.cpp plans with it; the unit tests check it
// covers every registry entry).
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "delam/scenario/models.hpp"
#include "delam/study/runner.hpp"
#include "delam/study/study.hpp"

namespace delam::study {

struct Step {
  std::string id;    ///< "A-open/coarse/run", "compare/<id>"
  std::string kind;  ///< run, export, lammps, generate, measure, compare, properties
  std::string case_name, model, comparison;
  std::vector<std::string> argv;
  std::filesystem::path cwd;
  std::filesystem::path output;  ///< the directory the step creates (relative to the study dir)
  std::filesystem::path log;     ///< relative to the study dir
  int cores = 1;
  std::vector<std::size_t> deps;
  /// files whose sha256 goes into the manifest (relative to output)
  std::vector<std::filesystem::path> hashed;
  std::string scenario_sha256;
  /// Seconds the step is expected to take before one of its kind has finished (the ETA):
  /// scenario::model_seconds_estimate for a model's run, a measured constant for the others;
  /// 0: no estimate.
  double estimate_s = 0;
};

/// What a model's steps are made from: one case of the study, the options of the run.
struct StepContext {
  const Study& study;
  const Case& c;
  const RunOptions& o;
  std::string delam;              ///< the delam executable
  std::string scen;               ///< the model's scenario file, relative to the study dir
  std::filesystem::path cdir;     ///< cases/<case>
  std::filesystem::path run_dir;  ///< cases/<case>/<model>
  std::function<Step(const std::string& kind)> step;  ///< a step of this case and model
};

struct StudyModel {
  std::string_view study_name;  ///< the scenario::kModels entry this completes
  /// The model's steps for one case, in order, each after the one before; the last is its run
  /// (measured and compared when the model has a run_id). Empty: nothing to run for this case.
  std::vector<Step> (*steps)(const StepContext&);
};

/// One entry per scenario::kModels entry, in its order.
std::span<const StudyModel> study_models();

/// The entry for study name `name`; throws delam::Error naming it when there is none.
const StudyModel& study_model(std::string_view name);

}  // namespace delam::study
