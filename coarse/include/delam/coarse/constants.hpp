#pragma once
// The coarse model's derived constants: the one place where the scenario's [coarse] values (given
// at coarsening c = 1), the layer count n and the coarsening c become the per-particle constants
// the model, its stability bound, its LAMMPS deck, the properties experiments and compare use
// (docs/coarsening.md).
#include <cstdint>
#include <vector>

#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// Every constant of the coarse model of a scenario, after the n-layer scalings and the
/// coarsening. The continuum sheet (E2D = 4 k_s / sqrt 3, kappa = sqrt 3 k_b), its areal density,
/// drag and loads do not depend on c; each particle stands for the area sqrt(3) a'^2 / 2.
struct Constants {
  double coarsening = 1;      ///< c
  int layers = 1;             ///< n
  double lattice = 0;         ///< a' = c a, A (scenario::coarse_lattice's spacing)
  double k_s = 0;             ///< bond stiffness n k_stretch, eV/A^2 (independent of c)
  double k_b = 0;             ///< improper stiffness n^3 k_bend, eV/rad^2 (independent of c)
  double mass = 0;            ///< c^2 mass, g/mol
  double damping = 0;         ///< c^2 gamma, eV ps/A^2
  double adhesion_force = 0;  ///< c^2 f, eV/A (constant adhesion; 0 for lj)
  double lj_epsilon = 0;      ///< c^2 eps per particle, eV (lj adhesion; 0 for constant)
  double lj_sigma = 0;        ///< A (a length: unscaled)
  double lj_cutoff = 0;       ///< A
  double approach_force = 0;  ///< c^2 f of the lj approach stage, eV/A (0: none)
  double wall_epsilon = 0;    ///< c^2 eps, eV/A^2
  double wall_cutoff = 0;     ///< A
  double indent_k = 0;        ///< c^2 K, eV/A^3
  double edge_spring_k = 0;   ///< c^2 k, eV/A^2
  std::vector<double> nucleus_force;   ///< c^2 f per nucleus (scenario order), eV/A
  double stress_area = 0;              ///< c^2 area per particle, A^2
  double stress_volume = 0;            ///< stress_area x layer_thickness x n, A^3
  double timestep = 0;                 ///< c dt, ps (the bond and bending frequencies fall by c)
  std::int64_t snapshot_interval = 0;  ///< round(steps / c), at least 1: same physical interval
  std::int64_t max_steps = 0;          ///< ceil(max_steps / c): same physical time
  double carbons_per_particle = 0;     ///< n rho sqrt(3)/2 a'^2 (scenario::lj_carbons_per_particle)
  /// Rest height of a flat sheet on the bare substrate under the constant adhesion, A: f
  /// balances the harmonic wall, z = r_c - f / (2 eps) (independent of c); 0 when there is no
  /// constant adhesion (lj, or f = 0).
  double rest_height = 0;
};

/// The constants of scenario s (its [coarse] table read as the values at c = 1, its layers, its
/// nuclei' forces, and coarse.coarsening). At c = 1 every value is the scenario's own, bit for
/// bit (x 1.0, / 1).
Constants derive_constants(const scenario::Scenario& s);

/// s with [coarse] and the nuclei' forces replaced by derive_constants(s)'s per-particle values
/// and coarsening = 1 (so coarsened(coarsened(s)) == coarsened(s)); text, hash and geometry are
/// s's. The scenario every coarse entry point (run, export, check) builds its model from.
scenario::Scenario coarsened(const scenario::Scenario& s);

}  // namespace delam::coarse

#include <string>

namespace delam::coarse {

/// Resolution of the coarsened lattice (docs/coarsening.md "Resolution limits"): how many lattice
/// spacings a' (A) fall on the smallest feature of each kind. 0 where the scenario has none.
struct Resolution {
  double spacings_per_radius = 0;   ///< R_min / a' (smallest particle radius)
  double spacings_per_nucleus = 0;  ///< w_min / a' (narrowest nucleus width)
  /// Expected wrinkle width 2 l, A, with l the length over which bending balances the adhesion
  /// load: l = (kappa / p)^(1/3), kappa = sqrt 3 k_b (eV), p = f / (sqrt 3 a^2 / 2) (eV/A^3) for
  /// the constant adhesion; l = (kappa / Gamma)^(1/2) with Gamma = eps (1 - 4 s6 + 4 s6^2) per
  /// particle area (s6 = (sigma / r_c)^6) for the lj adhesion. Independent of c.
  double wrinkle_width_A = 0;
  double spacings_per_wrinkle = 0;  ///< wrinkle_width_A / a'
};
Resolution resolution(const scenario::Scenario& s);

/// The documented limits (docs/coarsening.md, docs/validation/resolution-ladder.md): `scenario
/// check` warns below them. Radius 8: on the drape over two 8 nm particles the height profiles
/// leave the 2.5 A profile tolerance at 4 spacings per radius (c = 2, RMSE 7.8 A); nucleus 4: on
/// a 4 nm nucleus the profiles hold at 4 spacings per width (c = 2, RMSE 2.1 A), not at 2 (3.1 A).
inline constexpr double kMinSpacingsPerRadius = 8.0;
inline constexpr double kMinSpacingsPerNucleus = 4.0;
inline constexpr double kMinSpacingsPerWrinkle = 4.0;

/// The lines `delam scenario check` prints for the coarse model: the coarsening, every derived
/// constant with its scaling, what bounds the time step, the resolution figures and a "warning:"
/// line for each figure below its limit.
std::vector<std::string> describe_coarse_model(const scenario::Scenario& s);

}  // namespace delam::coarse
