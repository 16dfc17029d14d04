#pragma once
// Material properties of a sheet from virtual experiments: the arithmetic shared by every model
// (second differences, fits, curve analysis) and the closed forms they are checked against.
// Units: lengths A, energies eV, energy per area eV/A^2 (1 eV/A^2 = 16.0218 N/m = J/m^2).
#include <optional>
#include <string>
#include <vector>

namespace delam::properties {

/// 1 eV/A^2 in N/m (= J/m^2).
inline constexpr double kEvPerA2ToNPerM = 16.02176634;

/// One strained state of a periodic cell: engineering strains of the box (x = armchair for
/// graphene, x = the CG rows), and the relaxed energy relative to the unstrained cell per
/// unstrained area, eV/A^2.
struct StrainPoint {
  double exx = 0, eyy = 0;
  double energy_per_area = 0;
};

/// The nine strain states of the second-difference stencil: (0,0), (+-d,0), (0,+-d), (+-d,+-d).
std::vector<StrainPoint> strain_stencil(double strain);

/// 2D elastic constants of a sheet, eV/A^2: W = 1/2 C11 exx^2 + 1/2 C22 eyy^2 + C12 exx eyy.
struct ElasticConstants {
  double c11 = 0, c22 = 0, c12 = 0;
  double sigma_xx = 0, sigma_yy = 0;  ///< residual stress of the reference cell, eV/A^2
  double young_x() const { return c11 - c12 * c12 / c22; }  ///< E2D along x, eV/A^2
  double young_y() const { return c22 - c12 * c12 / c11; }  ///< E2D along y, eV/A^2
  double young() const { return 0.5 * (young_x() + young_y()); }
  double poisson_xy() const { return c12 / c22; }  ///< -eyy/exx under uniaxial x stress
  double poisson_yx() const { return c12 / c11; }
};

/// C from the stencil energies (strain_stencil order, energies per area): with W(e) the energy
/// per unstrained area as a function of the engineering strains,
///   sigma_xx = (W(+d,0) - W(-d,0)) / 2d,  C11 = (W(+d,0) - 2 W(0,0) + W(-d,0)) / d^2 - sigma_xx
///   C12 = (W(+d,+d) - W(+d,-d) - W(-d,+d) + W(-d,-d)) / 4 d^2
/// (a residual stress sigma adds sigma to the engineering-strain second derivative, since the
/// Green strain is e + e^2/2; it is zero for a relaxed reference and reported).
ElasticConstants elastic_from_stencil(const std::vector<StrainPoint>& points, double strain);

/// A rolled sheet: relaxed mean radius (A) and energy per (flat) area relative to the flat sheet.
struct BendingPoint {
  double radius = 0;           ///< A
  double energy_per_area = 0;  ///< eV/A^2
  int atoms = 0;
  std::string label;  ///< "(8,8) armchair" / "nx = 48"
};

/// Least-squares fit of w = E/A against u = 1/(2 R^2): w = kappa u + c u^2 (the u^2 term takes the
/// small-radius deviation), and the one-term fit w = kappa_linear u through the origin.
struct BendingFit {
  double kappa = 0;                ///< eV
  double quartic = 0;              ///< c, eV A^2
  double kappa_linear = 0;         ///< eV, one-term fit
  double rms_residual = 0;         ///< eV/A^2, of the two-term fit
  double rms_residual_linear = 0;  ///< eV/A^2, of the one-term fit
  /// (2 R^2 w - kappa) / kappa at the smallest radius: the small-radius deviation.
  double small_radius_deviation = 0;
};
BendingFit fit_bending(const std::vector<BendingPoint>& points);

/// Energy per area of a flat sheet at height h above the flat substrate.
struct AdhesionPoint {
  double height = 0;           ///< A
  double energy_per_area = 0;  ///< eV/A^2
};

/// What a sampled adhesion curve says. The curve has a finite work of adhesion when it is flat at
/// its far end (the last slope times the scanned height range is below 1e-6 of E(far) - E_min);
/// then Gamma = E(far) - E_min. Otherwise (the CG's
/// constant force) it keeps rising with the slope `tail_slope` and Gamma is not finite.
struct AdhesionAnalysis {
  bool finite = false;
  double work = 0;                ///< Gamma, eV/A^2 (finite only)
  double equilibrium_height = 0;  ///< h0 at the minimum (parabola through the lowest 3 samples), A
  double minimum = 0;             ///< E(h0), eV/A^2
  double range = 0;               ///< h - h0 where E climbs back to E_far - Gamma/10 (finite), A
  double tail_slope = 0;          ///< dE/dh at the far end, eV/A^3
};
AdhesionAnalysis analyse_adhesion(const std::vector<AdhesionPoint>& curve);

/// For a curve without finite work: the height (A) where E(h) - E_min reaches `work` (eV/A^2),
/// extrapolated linearly along the tail when beyond the samples.
double height_for_work(const std::vector<AdhesionPoint>& curve, const AdhesionAnalysis& a,
                       double work);

// ---- closed forms -------------------------------------------------------------------------

/// Harmonic bonds E = k (r - a)^2 on the triangular lattice (spacing a), affine (exact: every
/// site is a centre of inversion): per site 3 bonds and area sqrt(3)/2 a^2, and the sum over the
/// three bond directions of (n.e.n)^2 = 3/8 [(tr e)^2 + 2 e:e], so
///   W = sqrt(3) k / 4 [(tr e)^2 + 2 e:e]:  lambda = mu = sqrt(3) k / 2,
///   C11 = C22 = 3 sqrt(3) k / 2,  C12 = sqrt(3) k / 2,  E2D = 4 k / sqrt(3),  nu = 1/3.
/// k in eV/A^2 (the sheet's k_s = n k_stretch). Independent of a.
ElasticConstants triangular_spring_lattice(double k);

/// Harmonic dihedrals E = k_b (chi - pi)^2 per pair of triangles sharing an edge, chi the
/// dihedral angle LAMMPS' improper_style harmonic computes (flat: pi; bent by theta: pi - |theta|,
/// so E = k_b theta^2). On a surface z = x.K.x/2 the quadruplet across an edge with direction t
/// and in-plane normal m (wings at +-sqrt(3) a/2 m) folds by theta = a (3 K_mm - K_tt)/(2 sqrt 3).
/// A cylinder of curvature c: summed over the three edge directions (3 cos^2 - sin^2)^2 = 9, so
/// per site 3/4 k_b a^2 c^2, per area sqrt(3)/2 k_b c^2 = kappa c^2 / 2:  kappa = sqrt(3) k_b (eV;
/// k_b in eV/rad^2 is the sheet's n^3 k_bend). Leading order in a/R; independent of a.
double triangular_dihedral_kappa(double k_bend);

/// Per-atom 12-6 wall E(z) = 4 eps [(s/z)^12 - (s/z)^6] - E_lj(rc) for z < rc (fix wall/lj126),
/// eV; eps eV, sigma and rc A.
double lj126_wall(double z, double epsilon, double sigma, double cutoff);
/// Its work of adhesion per particle, eV: -min E = eps (1 - 4 (s/rc)^6 + 4 (s/rc)^12) (minimum at
/// 2^(1/6) s, rc beyond it). Times the number of atoms per area it is the sheet's Gamma.
double lj126_wall_depth(double epsilon, double sigma, double cutoff);

/// Delaminated-radius estimate R = r (4 E2D / 3 Gamma)^(1/4) (paper's formula with n E2D_layer =
/// the sheet's E2D), A; r A, E2D and Gamma eV/A^2.
double delaminated_radius(double particle_radius, double e2d, double work);
/// Elastocapillary length sqrt(kappa / Gamma), A.
double elastocapillary_length(double kappa, double work);

}  // namespace delam::properties
