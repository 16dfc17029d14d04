#pragma once
// `delam fvk --from-run`: the paper's Appendix D decay analysis on a coarse run with a wrinkle
// nucleus, beside the idealized FvK wrinkle's over the same fit ranges.
#include <filesystem>
#include <ostream>
#include <string>

#include "delam/fvk/study.hpp"

namespace delam::properties {

/// What fvk_from_run measures and where it writes.
struct FvkFromRun {
  fvk::FvkParameters parameters;  ///< the FvK wrinkle and the fit ranges (nm) of both analyses
  std::filesystem::path run;      ///< a coarse run directory whose scenario has a nucleus
  std::filesystem::path output;   ///< refused if it exists and is not empty; written atomically
  double slice_step_A = 2.5;      ///< sampling step along each slice, A
};

/// Measures `run` (delam measure, no plots), samples Tr(sigma) (GPa) on three slices through the
/// tip of nucleus 0's wrinkle (the measured tip if one grew beyond the nucleus end, else the
/// nucleus end): along the nucleus direction in front of the tip, back along it, and across it
/// to the left of from -> to, every slice_step_A, points with h > the measurement's wrinkle
/// threshold (2 A) or off the sheet NaN; fits |Tr| ~ r^-p over the parameters' ranges
/// (fvk::fit_slices), writes the decay outputs (fvk::write_decay_outputs), the FvK wrinkle's own
/// run without its convergence ladder under output/fvk, and output/summary.json
/// ("delam-fvk-from-run", version fvk::kDecayFormatVersion) with both sets of exponents. One
/// line per slice to `out`. Throws delam::Error (nothing written) for a run without a nucleus or
/// without per-atom stress, or invalid parameters (checked before the measurement).
void fvk_from_run(const FvkFromRun& request, std::ostream& out);

}  // namespace delam::properties
