#pragma once
// acos without a library call, so that SIMD loops calling it vectorize (the lattice kernel's
// bending term). Accurate to ~1e-16 relative; the reference path keeps std::acos.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace delam::coarse {

namespace detail {
inline constexpr int kAsinTerms = 25;

/// Taylor coefficients of asin(y) / y in y^2: c_k = (2k)! / (4^k (k!)^2 (2k + 1)).
constexpr std::array<double, kAsinTerms> asin_series() {
  std::array<double, kAsinTerms> c{};
  double binomial = 1;  // (2k)! / (4^k (k!)^2)
  for (int k = 0; k < kAsinTerms; ++k) {
    if (k > 0) binomial *= (2.0 * k - 1) / (2.0 * k);
    c[static_cast<std::size_t>(k)] = binomial / (2.0 * k + 1);
  }
  return c;
}
inline constexpr std::array<double, kAsinTerms> kAsin = asin_series();
}  // namespace detail

/// asin(y) for 0 <= y <= 0.5 to ~1e-16 relative (series truncated at 0.25^25 ~ 1e-15 * c_25).
[[gnu::always_inline]] inline double asin_small(double y) {
  const double t = y * y;
  double p = detail::kAsin[detail::kAsinTerms - 1];
#pragma GCC unroll 32
  for (int k = detail::kAsinTerms - 2; k >= 0; --k)
    p = p * t + detail::kAsin[static_cast<std::size_t>(k)];
  return y * p;
}

/// acos(c) for c in [-1, 1]: acos(c) = pi - 2 asin(y), y = sqrt((1 + c)/2); for y > 1/2,
/// asin(y) = pi/2 - 2 asin(sqrt((1 - y)/2)). One series evaluation per lane.
[[gnu::always_inline]] inline double acos_vectorizable(double c) {
  const double y = std::sqrt(0.5 * (1 + c));
  const bool big = y > 0.5;
  const double z = big ? std::sqrt(0.5 * (1 - y)) : y;
  const double a = asin_small(std::min(z, 0.5));
  return std::numbers::pi - 2 * (big ? 0.5 * std::numbers::pi - 2 * a : a);
}

/// The acos an evaluator uses: the C library's (reference path) or the series (SIMD loops).
struct LibmAcos {
  static double acos(double c) { return std::acos(c); }
};
struct SeriesAcos {
  [[gnu::always_inline]] static double acos(double c) { return acos_vectorizable(c); }
};

}  // namespace delam::coarse
