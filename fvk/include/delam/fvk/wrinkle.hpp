#pragma once
// The paper's idealized wrinkle (Appendix D, Eq. D1) and its Gaussian curvature, in closed form.
//
//   u(x, y) = A exp(-(x/w)^2) (1 - erf(sqrt(pi) y / l))
//
// The paper prints u = exp(-(x/w)^2)(1 - erf(sqrt(pi) y)): no amplitude and y not scaled by w.
// We read y in nm (tip length l = 1 nm) and the height in nm (A = 1 nm); both are parameters.
// The wrinkle is a Gaussian ridge of height 2A for y -> -infinity and ends at a tip around y = 0.
namespace delam::fvk {

/// Shape parameters of the idealized wrinkle, nm.
struct WrinkleShape {
  double amplitude_nm = 1.0;   ///< A: u = A at the tip (y = 0), 2A far behind it
  double width_nm = 2.0;       ///< w: Gaussian cross-section exp(-(x/w)^2) (the paper: 2 nm)
  double tip_length_nm = 1.0;  ///< l: erf(sqrt(pi) y / l); the paper's printed form is l = 1 nm
};

/// u and its first and second derivatives at one point; u in nm, u_x in 1, u_xx in 1/nm.
struct HeightDerivatives {
  double u = 0, ux = 0, uy = 0, uxx = 0, uyy = 0, uxy = 0;
};

/// u(x, y) and its derivatives (closed form), x and y in nm from the tip, the wrinkle along -y.
HeightDerivatives wrinkle_height(const WrinkleShape& s, double x_nm, double y_nm);

/// The two separable factors of the Gaussian curvature:
///   K_G = u_xx u_yy - u_xy^2 = A^2 [ (g g'')(x) (h h'')(y) - (g'^2)(x) (h'^2)(y) ]
/// with g(x) = exp(-(x/w)^2) and h(y) = 1 - erf(sqrt(pi) y / l). The source is therefore
/// localized (Gaussian in x and in y) even though u itself is a step along y. Units: 1/nm^2
/// after multiplying the x and y factors.
struct CurvatureFactors {
  double gg2 = 0, g1g1 = 0;  ///< x factors: g g'' and g'^2, 1/nm^2
  double hh2 = 0, h1h1 = 0;  ///< y factors: h h'' and h'^2, 1/nm^2
};
CurvatureFactors curvature_factors_x(const WrinkleShape& s, double x_nm);
CurvatureFactors curvature_factors_y(const WrinkleShape& s, double y_nm);

/// K_G = u_xx u_yy - u_xy^2 at (x, y), 1/nm^2.
double gaussian_curvature(const WrinkleShape& s, double x_nm, double y_nm);

/// First moment of K_G: p_y = integral of y K_G dx dy = -2 A^2 sqrt(pi/2) / w (nm; p_x = 0 and
/// the integral of K_G is 0 by symmetry and Gauss-Bonnet). It fixes the far field of the
/// biharmonic solution: Tr(sigma) -> E p_y y / (2 pi r^2), so along the axis (x = 0)
/// Tr(sigma) -> -E A^2 / (sqrt(2 pi) w y): a decay exponent of exactly 1, compressive in front
/// (y > 0), tensile behind; on the line through the tip (y = 0) this term vanishes and the next
/// (quadrupole) term decays as 1/x^2.
double curvature_dipole_nm(const WrinkleShape& s);

}  // namespace delam::fvk
