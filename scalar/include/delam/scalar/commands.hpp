#pragma once
// The work behind `delam scalar run`; the CLI only parses arguments and calls this.
#include <filesystem>
#include <ostream>

#include "delam/scenario/scenario.hpp"

namespace delam::scalar {

struct RunOptions {
  bool quiet = false;   ///< no progress lines
  bool resume = false;  ///< continue DIR.partial of an interrupted run from its checkpoint
};

/// `delam scalar run`: solve the scalar height-field model (Appendix B) on scenario `s` and write
/// `dir` (built as dir.partial, renamed when complete; an existing non-empty `dir` is refused
/// before any work): final.dump (LAMMPS text dump `id type x y z substrate_z attachment`, A, one
/// row per lattice site, ids j nx + i + 1), final.vtu (VTK XML quad mesh with height_A,
/// substrate_A, attachment and id point data), summary.json (parameters, iterations, residuals,
/// wall time, energy terms), scenario.toml and run.json (model "scalar"). Scenarios with [[nuclei]]
/// are refused: the scalar model has no in-plane lattice to pull up. While it runs, dir.partial
/// holds scenario.toml, run.json ("running"; "failed" with the reason after an error or a signal)
/// and, after every solve, checkpoint.json (the branches of the next solve and the history; written
/// atomically): `resume` continues from it, after refusing a dir.partial of another scenario
/// text or a checkpoint that does not fit the lattice, with the result of an uninterrupted run.
void run_scenario(const scenario::Scenario& s, const std::filesystem::path& dir,
                  const RunOptions& options, std::ostream& report);

/// Largest lattice `delam scalar run` accepts (the Cholesky factor of a 2000 x 2000 lattice is
/// about 4 GB).
inline constexpr long long kMaxSites = 4'000'000;

}  // namespace delam::scalar
