#pragma once
// The work behind `delam coarse ...`; the CLI only parses arguments and calls these.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>

#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// `delam coarse eval`: read positions and topology from a LAMMPS data file, evaluate the
/// scenario's model as LAMMPS `run 0` would, write a sorted text dump to `out` (atomically) and
/// print the energy of every term to `report`.
void eval_data_file(const scenario::Scenario& s, const std::filesystem::path& data,
                    const std::filesystem::path& out, std::ostream& report);

struct RunOptions {
  std::optional<std::int64_t> steps;  ///< fixed number of steps instead of the criterion
  bool quiet = false;
  int threads = 1;                    ///< threads of the force kernel (results do not depend on it)
};

/// `delam coarse run`: the paper's damped dynamics from the flat start. Writes into `dir`
/// (created as dir.partial and renamed when complete): final.data, final.dump, summary.json.
void run_scenario(const scenario::Scenario& s, const std::filesystem::path& dir,
                  const RunOptions& options, std::ostream& report);

/// `delam coarse export-lammps`: the model as a LAMMPS deck in `dir`.
void export_lammps(const scenario::Scenario& s, const std::filesystem::path& dir, std::ostream& report);

}  // namespace delam::coarse
