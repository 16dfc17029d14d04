// delam::fvk unit tests: the periodic polyharmonic solver against manufactured solutions
// (spectral accuracy), the Airy stresses and the sign of sigma_xy (equilibrium), the wrinkle's
// Gaussian curvature against finite differences of u, its dipole moment, and the power-law fitter
// on synthetic power laws.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "delam/fvk/airy.hpp"
#include "delam/fvk/power_law.hpp"
#include "delam/fvk/wrinkle.hpp"

namespace {

using namespace delam::fvk;

// chi = exp(-a r^2) on [-L/2, L/2)^2; periodic to machine precision when a L^2 >> 1.
struct Gaussian {
  double a;
  double f(double x, double y) const { return std::exp(-a * (x * x + y * y)); }
  double lap(double x, double y) const { return 4 * a * (a * (x * x + y * y) - 1) * f(x, y); }
  double bilap(double x, double y) const {
    const double r2 = x * x + y * y;
    return 16 * a * a * (a * a * r2 * r2 - 4 * a * r2 + 2) * f(x, y);
  }
  double dxx(double x, double y) const { return (4 * a * a * x * x - 2 * a) * f(x, y); }
  double dyy(double x, double y) const { return (4 * a * a * y * y - 2 * a) * f(x, y); }
  double dxy(double x, double y) const { return 4 * a * a * x * y * f(x, y); }
};

template <class F>
std::vector<double> sample(const PeriodicGrid& g, F fn) {
  std::vector<double> v(g.size());
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) v[g.index(i, j)] = fn(g.coord(i), g.coord(j));
  return v;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// max |phi - (chi - mean chi)| / max |chi|.
double solve_error(int n, int power) {
  const Gaussian G{0.25};  // width 2 nm
  const PeriodicGrid g{n, 40.0};
  const auto f =
      sample(g, [&](double x, double y) { return power == 2 ? G.bilap(x, y) : G.lap(x, y); });
  const auto phi = solve_polyharmonic(g, f, power);
  const auto chi = sample(g, [&](double x, double y) { return G.f(x, y); });
  const double m = mean(chi);
  double err = 0;
  for (std::size_t k = 0; k < chi.size(); ++k) err = std::max(err, std::abs(phi[k] - (chi[k] - m)));
  return err;
}

TEST(FvkSolver, BiharmonicManufacturedSolutionConvergesSpectrally) {
  const double e16 = solve_error(16, 2), e32 = solve_error(32, 2), e64 = solve_error(64, 2);
  const double e128 = solve_error(128, 2);
  // Exponential convergence: every doubling gains far more than the 16x of a 4th-order scheme,
  // down to round-off.
  EXPECT_LT(e32, e16 / 100) << e16 << " " << e32;
  EXPECT_LT(e64, 1e-9) << e64;
  EXPECT_LT(e128, 1e-11) << e128;
}

TEST(FvkSolver, LaplacianManufacturedSolutionConvergesSpectrally) {
  EXPECT_LT(solve_error(32, 1), solve_error(16, 1) / 100);
  EXPECT_LT(solve_error(128, 1), 1e-11);
}

TEST(FvkSolver, AiryStressesAreTheSecondDerivativesWithSigmaXyMinusChiXy) {
  const Gaussian G{0.25};
  const double E = 2400;
  const PeriodicGrid g{128, 40.0};
  // Choose K_G so that grad^4 chi = -E K_G holds for the Gaussian chi.
  const auto kg = sample(g, [&](double x, double y) { return -G.bilap(x, y) / E; });
  const AiryStress s = solve_airy(g, kg, E, Compatibility::biharmonic, true);
  double ex = 0, ey = 0, exy = 0, et = 0;
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) {
      const double x = g.coord(i), y = g.coord(j);
      const std::size_t k = g.index(i, j);
      ex = std::max(ex, std::abs(s.sxx[k] - G.dyy(x, y)));
      ey = std::max(ey, std::abs(s.syy[k] - G.dxx(x, y)));
      exy = std::max(exy, std::abs(s.sxy[k] + G.dxy(x, y)));
      et = std::max(et, std::abs(s.trace[k] - G.lap(x, y)));
    }
  EXPECT_LT(ex, 1e-11);
  EXPECT_LT(ey, 1e-11);
  EXPECT_LT(exy, 1e-11);
  EXPECT_LT(et, 1e-11);
  // Equilibrium: div sigma = 0 with sigma_xy = -chi_xy, and clearly not with the paper's +chi_xy.
  const auto div = stress_divergence(g, s.sxx, s.syy, s.sxy);
  std::vector<double> flipped(s.sxy.size());
  for (std::size_t k = 0; k < flipped.size(); ++k) flipped[k] = -s.sxy[k];
  const auto bad = stress_divergence(g, s.sxx, s.syy, flipped);
  double dmax = 0, bmax = 0;
  for (int c = 0; c < 2; ++c)
    for (std::size_t k = 0; k < div[c].size(); ++k) {
      dmax = std::max(dmax, std::abs(div[c][k]));
      bmax = std::max(bmax, std::abs(bad[c][k]));
    }
  EXPECT_LT(dmax, 1e-11);
  EXPECT_GT(bmax, 0.1);
}

TEST(FvkWrinkle, DerivativesAndGaussianCurvatureMatchFiniteDifferences) {
  const WrinkleShape s{1.3, 2.0, 1.0};
  const double h = 1e-4;
  auto u = [&](double x, double y) { return wrinkle_height(s, x, y).u; };
  for (double x : {-3.1, -1.0, 0.0, 0.7, 2.5})
    for (double y : {-2.0, -0.4, 0.0, 0.3, 1.1}) {
      const HeightDerivatives d = wrinkle_height(s, x, y);
      const double ux = (u(x + h, y) - u(x - h, y)) / (2 * h);
      const double uy = (u(x, y + h) - u(x, y - h)) / (2 * h);
      const double uxx = (u(x + h, y) - 2 * u(x, y) + u(x - h, y)) / (h * h);
      const double uyy = (u(x, y + h) - 2 * u(x, y) + u(x, y - h)) / (h * h);
      const double uxy =
          (u(x + h, y + h) - u(x + h, y - h) - u(x - h, y + h) + u(x - h, y - h)) / (4 * h * h);
      EXPECT_NEAR(d.ux, ux, 1e-7) << x << "," << y;
      EXPECT_NEAR(d.uy, uy, 1e-7) << x << "," << y;
      EXPECT_NEAR(d.uxx, uxx, 2e-5) << x << "," << y;
      EXPECT_NEAR(d.uyy, uyy, 2e-5) << x << "," << y;
      EXPECT_NEAR(d.uxy, uxy, 2e-5) << x << "," << y;
      EXPECT_NEAR(gaussian_curvature(s, x, y), uxx * uyy - uxy * uxy, 1e-4) << x << "," << y;
    }
  // The printed form of the paper: u(0, 0) = A, u -> 2A behind, 0 in front.
  EXPECT_DOUBLE_EQ(wrinkle_height(s, 0, 0).u, 1.3);
  EXPECT_NEAR(wrinkle_height(s, 0, -50).u, 2.6, 1e-12);
  EXPECT_NEAR(wrinkle_height(s, 0, 50).u, 0, 1e-12);
}

TEST(FvkWrinkle, CurvatureHasZeroIntegralAndTheAnalyticDipole) {
  const WrinkleShape s{1.0, 2.0, 1.0};
  const PeriodicGrid g{1024, 64.0};
  const double dA = g.spacing() * g.spacing();
  double q = 0, px = 0, py = 0, scale = 0;
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) {
      const double k = gaussian_curvature(s, g.coord(i), g.coord(j));
      q += k * dA;
      px += g.coord(i) * k * dA;
      py += g.coord(j) * k * dA;
      scale += std::abs(k) * dA;
    }
  EXPECT_LT(std::abs(q), 1e-10 * scale);
  EXPECT_LT(std::abs(px), 1e-10 * scale);
  EXPECT_NEAR(py, curvature_dipole_nm(s), 1e-9 * std::abs(py));
  EXPECT_NEAR(curvature_dipole_nm(s), -2 * std::sqrt(M_PI / 2) / 2.0, 1e-15);
}

TEST(FvkPowerLaw, ExactPowerLawsAreRecovered) {
  std::vector<double> r, v;
  for (int k = 1; k <= 200; ++k) {
    r.push_back(k * 0.5);
    v.push_back(-3.0 * std::pow(k * 0.5, -1.5));
  }
  const PowerLawFit f = fit_power_law(r, v, 5, 50);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.exponent, 1.5, 1e-12);
  EXPECT_LT(f.stderr_exponent, 1e-12);
  EXPECT_NEAR(f.prefactor, 3.0, 1e-10);
  EXPECT_EQ(f.sign, -1);
  EXPECT_EQ(f.points, 91);  // r = 5, 5.5, ..., 50
  EXPECT_DOUBLE_EQ(f.r_first_nm, 5);
  EXPECT_DOUBLE_EQ(f.r_last_nm, 50);
  EXPECT_NEAR(f.local_exponent_start, 1.5, 1e-10);
  EXPECT_NEAR(f.local_exponent_end, 1.5, 1e-10);
}

TEST(FvkPowerLaw, NoisyPowerLawWithinItsStandardErrorAndNaNsSkipped) {
  // Deterministic multiplicative scatter of 5 % (a fixed pseudo-random sequence).
  std::vector<double> r, v;
  unsigned state = 12345;
  for (int k = 0; k < 400; ++k) {
    state = state * 1103515245u + 12345u;
    const double noise = ((state >> 8) % 10000) / 10000.0 - 0.5;  // [-0.5, 0.5)
    const double x = 10 * std::pow(10.0, k / 200.0);              // 10 .. 1000
    r.push_back(x);
    v.push_back(7 * std::pow(x, -2.0) * (1 + 0.1 * noise));
  }
  v[50] = std::nan("");
  v[60] = 0;
  const PowerLawFit f = fit_power_law(r, v, 10, 1000);
  ASSERT_TRUE(f.valid);
  EXPECT_EQ(f.points, 398);
  EXPECT_GT(f.stderr_exponent, 1e-4);
  EXPECT_LT(f.stderr_exponent, 0.01);
  EXPECT_NEAR(f.exponent, 2.0, 4 * f.stderr_exponent);
  EXPECT_EQ(f.sign, 1);
}

TEST(FvkPowerLaw, TooFewPointsAndSignChangesAreReported) {
  const std::vector<double> r{1, 2, 3, 4, 5, 6}, v{1, -0.5, 0.3, -0.2, 0.1, -0.1};
  const PowerLawFit few = fit_power_law(r, v, 4.5, 6);
  EXPECT_FALSE(few.valid);
  EXPECT_NE(few.reason.find("2 usable"), std::string::npos) << few.reason;
  const PowerLawFit mixed = fit_power_law(r, v, 1, 6);
  EXPECT_FALSE(mixed.valid);
  EXPECT_EQ(mixed.sign, 0);
  EXPECT_NE(mixed.reason.find("change sign"), std::string::npos) << mixed.reason;
  const std::vector<double> r2{1, 1.2, 1.4, 1.6, 1.8}, v2{1, 0.8, 0.7, 0.6, 0.5};
  const PowerLawFit narrow = fit_power_law(r2, v2, 1, 2);
  EXPECT_FALSE(narrow.valid);
  EXPECT_NE(narrow.reason.find("factor 2"), std::string::npos) << narrow.reason;
  const auto z = sign_changes(r, v);
  ASSERT_EQ(z.size(), 5u);
  EXPECT_NEAR(z[0], 1 + 1.0 / 1.5, 1e-12);  // between (1, 1) and (2, -0.5)
}

}  // namespace
