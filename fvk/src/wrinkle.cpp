#include "delam/fvk/wrinkle.hpp"

#include <cmath>

namespace delam::fvk {

namespace {
constexpr double kPi = 3.14159265358979323846;

// g(x) = exp(-(x/w)^2) and its derivatives.
struct Along {
  double g, g1, g2;
};
Along gauss(double w, double x) {
  const double g = std::exp(-(x / w) * (x / w));
  return {g, -2 * x / (w * w) * g, (4 * x * x / (w * w * w * w) - 2 / (w * w)) * g};
}
// h(y) = 1 - erf(sqrt(pi) y / l) = erfc(...) and its derivatives.
Along step(double l, double y) {
  const double s = std::sqrt(kPi) * y / l;
  const double e = std::exp(-s * s);
  return {std::erfc(s), -2 / l * e, 4 * kPi * y / (l * l * l) * e};
}
}  // namespace

HeightDerivatives wrinkle_height(const WrinkleShape& s, double x, double y) {
  const Along g = gauss(s.width_nm, x), h = step(s.tip_length_nm, y);
  const double a = s.amplitude_nm;
  return {a * g.g * h.g,  a * g.g1 * h.g, a * g.g * h.g1,
          a * g.g2 * h.g, a * g.g * h.g2, a * g.g1 * h.g1};
}

CurvatureFactors curvature_factors_x(const WrinkleShape& s, double x) {
  const Along g = gauss(s.width_nm, x);
  CurvatureFactors f;
  f.gg2 = g.g * g.g2;
  f.g1g1 = g.g1 * g.g1;
  return f;
}

CurvatureFactors curvature_factors_y(const WrinkleShape& s, double y) {
  const Along h = step(s.tip_length_nm, y);
  CurvatureFactors f;
  f.hh2 = h.g * h.g2;
  f.h1h1 = h.g1 * h.g1;
  return f;
}

double gaussian_curvature(const WrinkleShape& s, double x, double y) {
  const CurvatureFactors fx = curvature_factors_x(s, x), fy = curvature_factors_y(s, y);
  return s.amplitude_nm * s.amplitude_nm * (fx.gg2 * fy.hh2 - fx.g1g1 * fy.h1h1);
}

double curvature_dipole_nm(const WrinkleShape& s) {
  // p_y = integral u_x u_xy = -(1/2) integral u_x^2 at y -> -inf = -2 A^2 integral g'^2 dx,
  // integral g'^2 dx = sqrt(pi/2) / w.
  return -2 * s.amplitude_nm * s.amplitude_nm * std::sqrt(kPi / 2) / s.width_nm;
}

}  // namespace delam::fvk
