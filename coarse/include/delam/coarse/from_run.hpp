#pragma once
// `delam coarse run S --from RUN`: the start state of a run taken from another run's final state.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "delam/common/vec3.hpp"
#include "delam/scenario/lattice.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// The start state a --from run begins with, and its provenance for run.json / summary.json.
struct FromRunStart {
  std::filesystem::path run;  ///< the source run directory, absolute
  std::string scenario_name;  ///< of the source run
  std::uint64_t scenario_hash = 0;
  double lattice_A = 0;  ///< the source's lattice constant, A
  int particles = 0;     ///< the source's particle count
  std::vector<Vec3> x;   ///< interpolated onto the target lattice, A (unwrapped)
};

/// The final state of the complete native coarse run in `run` (run.json model "coarse", status
/// "complete"; its scenario and final_data, every path confined to `run`), interpolated onto
/// `target`'s lattice (interpolate_sheet, margin: one source lattice spacing). Velocities are
/// not carried (the run starts at rest). Throws delam::InputError (one line, naming run.json or
/// the run) for anything else: not a run, another model, unfinished, a path leaving the
/// directory, a final_data that does not fit its scenario, a sheet that does not cover this one.
FromRunStart load_from_run(const std::filesystem::path& run, const scenario::Scenario& target,
                           const scenario::SheetLattice& target_lattice);

}  // namespace delam::coarse
