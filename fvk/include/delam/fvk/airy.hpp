#pragma once
// Periodic spectral (FFTW) solution of the Airy stress function of a sheet with an imposed
// out-of-plane shape (paper Appendix D).
//
// Foppl-von Karman compatibility for a sheet that deforms only out of plane, with Airy function
// chi (sigma_xx = chi_yy, sigma_yy = chi_xx, sigma_xy = -chi_xy):
//     grad^4 chi = -E K_G,   K_G = u_xx u_yy - u_xy^2
// The paper prints grad^2 chi + E K_G = 0 (one Laplacian); both are offered (Compatibility).
// The paper prints sigma_xy = +chi_xy. With sigma_xx = chi_yy and sigma_yy = chi_xx, equilibrium
// d_x sigma_xx + d_y sigma_xy = chi_yyx +- chi_xyy vanishes for every chi only with the minus
// sign (Landau & Lifshitz, Theory of Elasticity, Sec. 7), which is what we use; the trace, the
// quantity the paper shows, does not depend on it.
#include <cstddef>
#include <span>
#include <vector>

namespace delam::fvk {

/// A square periodic grid of n x n nodes over [-L/2, L/2)^2: x_i = -L/2 + i L/n, so x = 0 is
/// node n/2 (n even). Arrays on it are row-major [j][i] (y rows), size n*n.
struct PeriodicGrid {
  int n = 0;
  double extent_nm = 0;
  double spacing() const { return extent_nm / n; }
  double coord(int i) const { return -0.5 * extent_nm + i * spacing(); }
  std::size_t size() const { return static_cast<std::size_t>(n) * static_cast<std::size_t>(n); }
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
  }
};

/// Which compatibility equation relates chi to the Gaussian curvature.
enum class Compatibility {
  biharmonic,  ///< grad^4 chi = -E K_G (Foppl-von Karman)
  laplacian,   ///< grad^2 chi = -E K_G (as printed in the paper)
};

/// Solve (grad^2)^power phi = f on the periodic grid by FFT (FFTW, double precision).
/// The k = 0 mode of f is dropped (the periodic problem needs a zero-mean source) and phi has
/// zero mean. f: n*n values (units U); returns phi, n*n values in U nm^(2 power).
/// Spectrally accurate for smooth periodic f. power >= 1.
std::vector<double> solve_polyharmonic(const PeriodicGrid& g, std::span<const double> f, int power);

/// Airy stress of a sheet with Gaussian curvature K_G on the grid.
struct AiryStress {
  std::vector<double> chi;            ///< GPa nm^2 (with the components only)
  std::vector<double> trace;          ///< sigma_xx + sigma_yy = grad^2 chi, GPa
  std::vector<double> sxx, syy, sxy;  ///< GPa (empty unless requested)
  double source_mean = 0;             ///< mean of -E K_G dropped with the k = 0 mode, GPa/nm^2
};

/// Solve for chi with (grad^2)^p chi = -E K_G (p = 2 biharmonic, 1 laplacian), E in GPa,
/// K_G in 1/nm^2 (n*n values); stresses are spectral derivatives of chi, in GPa.
AiryStress solve_airy(const PeriodicGrid& g, std::span<const double> gaussian_curvature,
                      double youngs_modulus_GPa, Compatibility eq, bool components);

/// div(sigma) = (d_x sxx + d_y sxy, d_x sxy + d_y syy) of stress fields on the grid (spectral
/// derivatives), GPa/nm; two n*n arrays. Used to check the sign of sigma_xy.
std::vector<std::vector<double>> stress_divergence(const PeriodicGrid& g,
                                                   std::span<const double> sxx,
                                                   std::span<const double> syy,
                                                   std::span<const double> sxy);

}  // namespace delam::fvk
