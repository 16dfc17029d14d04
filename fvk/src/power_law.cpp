#include "delam/fvk/power_law.hpp"

#include <fmt/format.h>

#include <cmath>

#include "delam/common/error.hpp"

namespace delam::fvk {

namespace {

struct Line {
  double slope = 0, intercept = 0, slope_se = 0, r2 = 0;
};

// Ordinary least squares y = a + b x with the standard error of b.
Line least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
    syy += (y[k] - my) * (y[k] - my);
  }
  Line l;
  l.slope = sxy / sxx;
  l.intercept = my - l.slope * mx;
  double rss = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double e = y[k] - (l.intercept + l.slope * x[k]);
    rss += e * e;
  }
  l.slope_se = x.size() > 2 ? std::sqrt(rss / (n - 2) / sxx) : 0;
  l.r2 = syy > 0 ? 1 - rss / syy : 1;
  return l;
}

}  // namespace

PowerLawFit fit_power_law(std::span<const double> r, std::span<const double> v, double r_min,
                          double r_max, double abs_floor) {
  if (r.size() != v.size()) throw Error("fvk: fit_power_law needs r and v of the same length");
  PowerLawFit fit;
  fit.r_min_nm = r_min;
  fit.r_max_nm = r_max;
  std::vector<double> lx, ly;
  int positive = 0, negative = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    if (!(r[k] >= r_min && r[k] <= r_max) || !(r[k] > 0)) continue;
    if (!std::isfinite(v[k]) || !(std::abs(v[k]) > abs_floor)) continue;
    lx.push_back(std::log(r[k]));
    ly.push_back(std::log(std::abs(v[k])));
    (v[k] > 0 ? positive : negative)++;
    if (fit.points == 0) fit.r_first_nm = r[k];
    fit.r_last_nm = r[k];
    ++fit.points;
  }
  if (fit.points < 4) {
    fit.reason =
        fmt::format("{} usable point(s) in [{}, {}] nm (needs 4 finite ones with |v| > {:.3g})",
                    fit.points, r_min, r_max, abs_floor);
    return fit;
  }
  fit.sign = negative == 0 ? 1 : (positive == 0 ? -1 : 0);
  if (fit.sign == 0) {
    const auto z = sign_changes(r, v);
    double at = 0;
    for (double x : z)
      if (x >= r_min && x <= r_max) {
        at = x;
        break;
      }
    fit.reason =
        fmt::format("the values change sign in [{}, {}] nm (at r = {:.3g} nm)", r_min, r_max, at);
    return fit;
  }
  if (fit.r_last_nm < 2 * fit.r_first_nm) {
    fit.reason = fmt::format("the usable points span [{:.3g}, {:.3g}] nm: less than a factor 2",
                             fit.r_first_nm, fit.r_last_nm);
    return fit;
  }
  const Line l = least_squares(lx, ly);
  fit.valid = true;
  fit.exponent = -l.slope;
  fit.stderr_exponent = l.slope_se;
  fit.prefactor = std::exp(l.intercept);
  fit.r_squared = l.r2;
  // Local exponents: the slopes of the first and of the last quarter of the points (>= 2).
  const std::size_t q = std::max<std::size_t>(2, lx.size() / 4);
  const std::vector<double> x0(lx.begin(), lx.begin() + q), y0(ly.begin(), ly.begin() + q);
  const std::vector<double> x1(lx.end() - q, lx.end()), y1(ly.end() - q, ly.end());
  fit.local_exponent_start = -least_squares(x0, y0).slope;
  fit.local_exponent_end = -least_squares(x1, y1).slope;
  return fit;
}

std::vector<double> sign_changes(std::span<const double> r, std::span<const double> v) {
  std::vector<double> z;
  std::size_t last = r.size();
  for (std::size_t k = 0; k < r.size() && k < v.size(); ++k) {
    if (!std::isfinite(v[k]) || v[k] == 0) continue;
    if (last < r.size() && (v[last] > 0) != (v[k] > 0))
      z.push_back(r[last] + (r[k] - r[last]) * v[last] / (v[last] - v[k]));
    last = k;
  }
  return z;
}

std::vector<PowerLawFit> fit_slices(const std::vector<Slice>& slices, const FitRanges& ranges,
                                    double abs_floor) {
  std::vector<PowerLawFit> fits;
  for (const Slice& s : slices) {
    const bool across = s.name.rfind("across", 0) == 0;
    fits.push_back(fit_power_law(s.r_nm, s.trace_GPa,
                                 across ? ranges.across_min_nm : ranges.along_min_nm,
                                 across ? ranges.across_max_nm : ranges.along_max_nm, abs_floor));
  }
  return fits;
}

}  // namespace delam::fvk
