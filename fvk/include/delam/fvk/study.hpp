#pragma once
// `delam fvk`: the idealized wrinkle's stress trace, its slices and decay exponents, with the
// grid/extent convergence evidence; and the shared writer of decay outputs (also used for the
// coarse-grained model's slices by `delam fvk --from-run`).
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "delam/fvk/airy.hpp"
#include "delam/fvk/power_law.hpp"
#include "delam/fvk/wrinkle.hpp"

namespace delam::fvk {

inline constexpr int kDecayFormatVersion = 1;

struct FvkParameters {
  WrinkleShape shape;
  double youngs_modulus_GPa = 2400;  ///< the paper's E = 2.4 TPa
  int grid_points = 4096;            ///< n (even), per side
  double extent_nm = 1024;           ///< L, periodic cell side (spacing 0.25 nm)
  Compatibility equation = Compatibility::biharmonic;
  FitRanges ranges;
  /// Add the leading (1/L^2) periodic-image term back, see image_correction(); false: the raw
  /// periodic solution.
  bool image_correction = true;
  bool convergence = true;         ///< also solve at L/4, L/2 (same spacing) and n/2, n/4 (same L)
  double map_half_width_nm = 100;  ///< the Tr(sigma) map written: |x|, |y| <= this
  bool plots = true;
  bool quiet = false;
};

/// The leading effect of the periodic images on the biharmonic trace. The periodic Green's
/// function of grad^2 with zero mean on an L x L cell is G(r) = ln(r)/(2 pi) - r^2/(4 L^2) + c
/// + O(r^4/L^4) (the r^2 term is isotropic by the square's symmetry), so for the source -E K_G
/// with zero integral the periodic trace is the infinite-sheet trace plus
///     -E (p . r) / (2 L^2) + E M2 / (4 L^2),   p = int r K_G dA (nm), M2 = int r^2 K_G dA (nm^2)
/// (errors O(r^3/L^4)). image_correction() returns the term to ADD to the periodic trace, GPa.
struct CurvatureMoments {
  double integral = 0, px_nm = 0, py_nm = 0, m2_nm2 = 0;
};
CurvatureMoments curvature_moments(const PeriodicGrid& g, const std::vector<double>& k);
double image_correction(const CurvatureMoments& m, double youngs_GPa, double extent_nm, double x_nm,
                        double y_nm);

/// A Tr(sigma) map on a regular grid (row-major [j][i]), for the outputs.
struct TraceMap {
  std::vector<double> x_nm, y_nm, trace_GPa;  ///< trace_GPa: y_nm.size() x x_nm.size(), NaN masked
};

/// Everything the decay outputs hold (HDF5 format "delam-fvk-decay", version 1).
struct DecayReport {
  std::string source;  ///< "fvk" or "coarse"
  std::string title;
  TraceMap map;
  std::vector<Slice> slices;
  std::vector<PowerLawFit> fits;                              ///< one per slice, same order
  double tip_x_nm = 0, tip_y_nm = 0, axis_x = 0, axis_y = 1;  ///< tip and front direction
};

/// Write DIR/decay.h5, DIR/slices.csv, DIR/trace_map.csv and (plots) DIR/trace_map.png and
/// DIR/slices.png through fvk_plots.py. `dir` must exist (a staging directory).
void write_decay_outputs(const DecayReport& report, const std::filesystem::path& dir, bool plots);

/// The fits as a JSON object text {name: {exponent, stderr, fit_range_nm, ...}}.
std::string fits_json(const std::vector<PowerLawFit>& fits, const std::vector<Slice>& slices);

/// Refuse impossible parameters (delam::Error naming the option): odd or tiny grids, a spacing
/// above min(w, l)/4, fit ranges beyond L/4, non-positive sizes.
void validate_parameters(const FvkParameters& p);

/// `delam fvk ... -o DIR`: DIR built atomically (StagedDirectory), refused if it exists and is
/// not empty. Writes the decay outputs and summary.json; progress lines go to `log`.
void run_fvk(const FvkParameters& p, const std::filesystem::path& dir, std::ostream& log);

/// Where fvk_plots.py is: $DELAM_FVK_PLOTS_SCRIPT, <binary>/../share/delam/, the source tree.
std::filesystem::path fvk_plots_script();

}  // namespace delam::fvk
