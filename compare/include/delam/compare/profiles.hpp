#pragma once
// Height (and stress-trace) profiles along lines, the paper's "parallel and perpendicular"
// profiles through a particle pair, stress slices along and across a ridge, sigma_zz / Tr(sigma).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "delam/compare/height.hpp"
#include "delam/compare/wrinkles.hpp"

namespace delam::compare {

/// A straight line through (cx, cy) along the unit vector (ux, uy), from s = -half to +half, A.
struct ProfileLine {
  std::string name;
  double cx = 0, cy = 0, ux = 1, uy = 0, half = 0;
};

/// A line from (x0, y0) to (x1, y1) in nm, named `name`.
ProfileLine line_from_points_nm(const std::string& name, double x0, double y0, double x1,
                                double y1);

/// The default profiles: for the particle pair (i, j) (default the first two particles) the
/// line through both centres ("parallel", s = 0 at their midpoint, s > 0 towards j) and the
/// perpendicular through the midpoint ("perpendicular"), each spanning the whole grid; with one
/// particle the x and y lines through it; with none the x and y axes.
std::vector<ProfileLine> default_profile_lines(
    const scenario::Scenario& s, const Grid& g,
    std::optional<std::pair<int, int>> pair = std::nullopt);

/// Lengthen a line (keeping its centre and direction) to span the grid's extent.
ProfileLine span_grid(ProfileLine line, const Grid& g);

struct Profile {
  ProfileLine line;
  std::vector<double> s_nm, x_nm, y_nm;
  std::vector<double> h_A;        ///< NaN off the sheet
  std::vector<double> trace_GPa;  ///< NaN off the sheet or without stress
};

/// Sample a field along a line every `step_A` (exact interpolation on the sheet's triangulation).
Profile sample_profile(const HeightField& f, const ProfileLine& line, double step_A);

struct StressSummary {
  bool available = false;
  double trace_min_GPa = 0, trace_max_GPa = 0;
  /// sigma_zz against the trace over the sheet outside the caps and the wrinkle interiors
  /// (h <= threshold): RMS ratio and max |sigma_zz| / max |Tr|. The paper: ~1e-2.
  double sigma_zz_over_trace_rms = 0, sigma_zz_over_trace_max = 0;
  int ridge = -1;  ///< ridge the slices cut (the longest), -1 none
  Profile along, across;
};

/// Stress summary and slices along the longest ridge's axis and across it (through its free tip
/// if it has one, else through its middle).
StressSummary summarize_stress(const HeightField& f, const WrinkleMetrics& w, double step_A);

}  // namespace delam::compare
