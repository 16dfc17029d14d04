#pragma once
// The model registry: one entry per model a study can run (kModels), read by the study file
// reader, planner, executor, Slurm emitter and report (study/), by `delam properties`
// (properties/) and by compare's run loader (its run.json id and sheet kind). It lives here,
// below compare/ and study/, because a model's identity and its cost are functions of a scenario
// alone; how a case becomes a model's steps (argv lists) is the study's part of the entry
// (study/src/model_steps.cpp, keyed by study_name). docs/adding-a-model.md lists the files a
// new model touches.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace delam::scenario {

struct Scenario;

/// What a model's run directory holds, as compare's loader reads it.
enum class ModelSheet {
  coarse,     ///< the coarse lattice (ids 1..N in lattice order)
  scalar,     ///< the scalar height field's square lattice
  atomistic,  ///< graphene atoms (sheet types picked from the data file)
  none,       ///< writes no run directory (the properties table)
};

/// What a model's step cost scales with (ModelInfo::rate is per one of these per step).
enum class CostBasis {
  none,          ///< no estimate (the step's cost is not a sheet x steps product)
  cg_particles,  ///< coarse_lattice(s).count() x coarse.max_steps
  scalar_sites,  ///< scalar_lattice(s).count() x scalar.max_iterations
  sheet_atoms,   ///< graphene atoms (sheet area / 2.6193 A^2) x (contact + relax step caps)
};

struct ModelInfo {
  std::string_view study_name;  ///< as written in study files: "coarse", "A", ...
  /// run.json "model" of the model's run directory ("atomistic-A"); empty: no run directory.
  std::string_view run_id;
  /// A second name compare's loader reads as run_id (--model, run.json): the study name where
  /// it differs from run_id, so that "A" and "atomistic-A" are one model. Empty: none.
  std::string_view alias;
  ModelSheet sheet;
  bool uses_lammps;    ///< a step runs `lmp` (checked before any work)
  bool uses_mpi;       ///< its LAMMPS step runs on --np ranks under the MPI launcher
  bool uses_threads;   ///< its run step runs on --threads threads (Slurm --cpus-per-task)
  bool resumes;        ///< its run step continues an interrupted staging directory (--resume)
  bool in_properties;  ///< `delam properties --models` measures it
  std::string_view atomistic_letter;  ///< atomistic.model of its scenario ("A"/"B"), else empty
  std::string_view description;
  std::string_view outputs;  ///< what its run directory holds (docs, `delam study check`)
  CostBasis cost;
  /// Measured throughput, basis units x steps per second on one core (one rank / thread),
  /// used for a study's ETA until a step of the model has finished; 0 with CostBasis::none.
  double rate_per_s;
  std::string_view rate_source;  ///< where the rate was measured
};

/// Every model, in the canonical order of lists and reports.
inline constexpr ModelInfo kModels[] = {
    {"coarse", "coarse", "", ModelSheet::coarse, false, false, true, true, true, "",
     "the native CG model (delam coarse run)",
     "run.json, scenario.toml, final.dump, trajectory.h5md", CostBasis::cg_particles, 9.4e6,
     "docs/validation/performance.md: 9.41 M particle-steps/s on one AVX2 core (22.5 M on "
     "AVX-512)"},
    {"coarse-lammps", "coarse-lammps", "", ModelSheet::coarse, true, true, false, false, true, "",
     "the CG model as a LAMMPS deck (delam coarse export-lammps + lmp)",
     "run.json, in.coarse.lmp, data file, log.lammps, final.dump", CostBasis::cg_particles, 2.5e6,
     "docs/validation/performance.md: LAMMPS improper deck, 2.55-3.54 M particle-steps/s per "
     "rank"},
    {"A", "atomistic-A", "A", ModelSheet::atomistic, true, true, false, false, true, "A",
     "AIREBO graphene on an LJ wall (delam atomistic, model A)",
     "run.json, in.lmp, data file, CH.airebo, log.lammps, final.dump", CostBasis::sheet_atoms,
     1.2e5,
     "docs/validation/medium-rung.md: AIREBO 1.2-3e5 atom-steps/s per core of an idle machine "
     "(3.4e4 under load)"},
    {"B", "atomistic-B", "B", ModelSheet::atomistic, true, true, false, false, true, "B",
     "AIREBO graphene on frozen Tersoff Si (delam atomistic, model B)",
     "run.json, in.lmp, data file, CH.airebo, SiC_CSi.tersoff, log.lammps, final.dump",
     CostBasis::sheet_atoms, 1.2e5,
     "as A (the sheet's AIREBO dominates; the frozen Si is not integrated): not measured "
     "separately"},
    {"scalar", "scalar", "", ModelSheet::scalar, false, false, false, true, false, "",
     "the scalar height-field model (delam scalar run)", "run.json, scenario.toml, final.dump",
     CostBasis::scalar_sites, 1.1e6,
     "docs/validation/paper-fig7-scalar-vs-cg.md: 22,500 sites, ~10 s per run at the 500 "
     "iteration cap"},
    {"properties", "", "", ModelSheet::none, false, false, false, false, false, "",
     "material properties (delam properties: E2D, Poisson, kappa, adhesion, derived lengths), "
     "once per distinct material",
     "properties.json, properties.txt", CostBasis::none, 0, ""},
};

/// kModels as a span (range-for, algorithms).
constexpr std::span<const ModelInfo> models() { return kModels; }

/// The entry whose study_name is `name`, or nullptr.
const ModelInfo* model_by_study_name(std::string_view name);

/// The entry whose run_id or alias is `id` (run.json "model", --model), or nullptr.
const ModelInfo* model_by_run_id(std::string_view id);

/// The study names, ", "-separated, in kModels order (error messages).
std::string study_model_names();

/// The run.json ids, ", "-separated, in kModels order (error messages); models without a run
/// directory are left out.
std::string run_model_ids();

/// The work of one run of `model` on scenario `s` in CostBasis units x steps (at most:
/// the step caps; damped runs usually stop earlier), 0 for CostBasis::none.
double model_work(const ModelInfo& model, const Scenario& s);

/// Estimated seconds of one run of `model` on `s` on `cores` cores (ranks or threads, as the
/// study runs it): model_work / (rate_per_s x cores); 0 when the model has no estimate.
double model_seconds_estimate(const ModelInfo& model, const Scenario& s, int cores);

}  // namespace delam::scenario
