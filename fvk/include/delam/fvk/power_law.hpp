#pragma once
// Power-law decay fits on plain arrays, shared by the FvK solution (`delam fvk`) and the
// coarse-grained model's stress slices (`delam fvk --from-run`): one definition for both.
#include <span>
#include <string>
#include <vector>

namespace delam::fvk {

/// Least squares of ln|v| = ln C - alpha ln r over the points with r_min <= r <= r_max,
/// finite v != 0. exponent = alpha (a decay exponent: |v| ~ r^-alpha); stderr_exponent is the
/// standard error of the slope, sqrt(s^2 / S_rr) with s^2 = RSS / (n - 2), S_rr = sum (ln r -
/// mean)^2. For a smooth deterministic field it measures curvature in log-log, not noise, so
/// the local exponents at both ends of the range are reported too (slopes of the first and last
/// quarter of the points). valid is false (reason says why) with fewer than 4 usable points,
/// when they span less than a factor 2 in r, or when v changes sign in the range (|v| through a
/// zero crossing is no power law).
struct PowerLawFit {
  bool valid = false;
  std::string reason;
  double exponent = 0, stderr_exponent = 0;
  double prefactor = 0;                  ///< C in |v| = C r^-alpha (units of v times nm^alpha)
  double r_min_nm = 0, r_max_nm = 0;     ///< the requested range
  double r_first_nm = 0, r_last_nm = 0;  ///< the points actually used
  int points = 0;
  int sign = 0;          ///< +1 / -1 when every used v has that sign, 0 when it changes
  double r_squared = 0;  ///< of the log-log fit
  double local_exponent_start = 0, local_exponent_end = 0;
};

/// Fit |v(r)| ~ C r^-alpha (see PowerLawFit); r in nm, v in any unit; same lengths. Points with
/// |v| <= abs_floor are left out (a field that is zero to round-off has no decay exponent).
PowerLawFit fit_power_law(std::span<const double> r_nm, std::span<const double> v, double r_min_nm,
                          double r_max_nm, double abs_floor = 0);

/// Distances (nm) where v changes sign between consecutive finite samples (linear
/// interpolation), in order.
std::vector<double> sign_changes(std::span<const double> r_nm, std::span<const double> v);

/// A stress slice: distance from the wrinkle tip (nm, > 0) and Tr(sigma) there (GPa, NaN where
/// not measured, e.g. inside a wrinkle or off the sheet).
struct Slice {
  std::string name;  ///< "along_front", "along_behind", "across"
  std::vector<double> r_nm, trace_GPa;
};

/// Fit ranges of the three slices, nm.
struct FitRanges {
  double along_min_nm = 20, along_max_nm = 100;
  double across_min_nm = 20, across_max_nm = 100;
};

/// Fit every slice with the range of its kind (names starting "across" use the across range).
std::vector<PowerLawFit> fit_slices(const std::vector<Slice>& slices, const FitRanges& ranges,
                                    double abs_floor = 0);

}  // namespace delam::fvk
