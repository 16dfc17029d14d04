#pragma once
// The scalar height-field ("fuse") model of the paper's Appendix B on a square lattice:
//
//   B grad^4 z - E grad^2 z + f(z - s) + p = 0,
//   f(d) = kappa d (d <= 0: contact), k d (0 < d <= z*: adhered), 0 (d > z*: delaminated),
//
// z(x, y) the sheet height, s(x, y) the substrate height (plane z = 0 and the particles' upper
// surfaces), p a uniform downward load. Solved as the paper describes: for a fixed assignment of
// every site to a branch of f the equation is linear, K z = b; solve it (sparse Cholesky),
// re-assign every site by the branch its d = z - s falls in, and repeat until no site changes.
// Units: nm and eV throughout (heights nm, B eV, E eV/nm^2, k and kappa eV/nm^4, p eV/nm^3).
// README "Scalar height-field model" states the sign and unit choices against the paper.
#include <Eigen/SparseCore>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "delam/scenario/lattice.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::scalar {

/// The branch of f a site is on.
enum class Attachment : std::uint8_t {
  contact = 0,  ///< d <= tolerance: kappa d (hard repulsion; two-sided while on this branch)
  adhered = 1,  ///< tolerance < d <= z*: k d
  free = 2,     ///< d > z*: delaminated, no substrate force
};

/// Typed parameters of one solve (from the scenario's [scalar] table and [sheet]).
struct Material {
  double bending = 1.0;        ///< B, eV (already scaled by layers^3)
  double tension = 2.0e3;      ///< E, eV/nm^2 (already scaled by layers)
  double adhesion_k = 5.0;     ///< k, eV/nm^4
  double contact_kappa = 1e4;  ///< kappa, eV/nm^4
  double z_star = 0.0;         ///< z*, nm
  double pressure = 0.0;       ///< p, eV/nm^3 (downward)
};

/// The material of scenario `s`: [scalar] with B n^3 and E n for n layers.
Material material_of(const scenario::Scenario& s);

/// Square lattice in nm: nx x ny sites of spacing a, site (i, j) at index j nx + i.
struct Grid {
  int nx = 0, ny = 0;
  double a = 0.5;  ///< nm
  bool periodic = false;
  int count() const { return nx * ny; }
  /// Site (i, j) wrapped when periodic, -1 when off an open grid.
  int site(int i, int j) const;
  double x(int i) const { return (i - (nx - 1) / 2.0) * a; }  ///< nm
  double y(int j) const { return (j - (ny - 1) / 2.0) * a; }  ///< nm
};

/// The scenario's scalar lattice (scenario::scalar_lattice) in nm.
Grid grid_of(const scenario::Scenario& s);

/// Substrate height s_i, nm, one per site (index j nx + i): max of 0 and, over the scenario's
/// spheres (radius R resting on z = 0, centre (cx, cy, R)), R + sqrt(R^2 - r^2) for in-plane
/// distance r < R (minimum image on periodic grids). Overhangs are not representable: a height
/// field sees only the upper hemisphere.
std::vector<double> substrate_height(const scenario::Scenario& s, const Grid& g);

/// The elastic stiffness matrix K (n x n, n = nx ny, eV/nm^2 per nm of height: K z is the force
/// on each site, eV/nm) of the discrete energy
///   W_el = (B / 2a^2) sum_{i interior} (L z)_i^2 + (E / 2) sum_{bonds <ij>} (z_i - z_j)^2,
/// L z_i = sum_{4 neighbours} z_j - 4 z_i (so (L z)_i / a^2 is the 5-point Laplacian), bonds the
/// nearest-neighbour pairs. "Interior" is every site with four neighbours: all sites of a
/// periodic grid; on an open grid the edge rows and columns carry no bending term, so rigid
/// translations and tilts cost no bending energy (free edges, natural boundary conditions).
/// K / a^2 is the discrete B grad^4 - E grad^2 (13-point stencil). Lower and upper triangles
/// are both stored.
Eigen::SparseMatrix<double> elastic_matrix(const Grid& g, double bending, double tension);

/// Where a solve stands before its next linear solve: enough to continue it after a kill with
/// the same iterations, branches and result as if it had never stopped (`delam scalar run
/// --resume`). Written after every solve; sizes: attachment one per site (n = nx ny), changes
/// and seen one per solve so far.
struct SolveProgress {
  std::vector<Attachment> attachment;  ///< the branches the next solve uses, per site
  std::int64_t iterations = 0;         ///< linear solves done
  std::int64_t factorizations = 0;     ///< numeric factorizations done
  std::vector<std::int64_t> changes;   ///< sites that changed branch after each solve done
  /// Hash of every assignment met so far, the start included (cycle detection).
  std::vector<std::uint64_t> seen;
  double solve_seconds = 0;  ///< wall time of the factorizations and solves done, s
};

struct SolveOptions {
  std::int64_t max_iterations = 500;
  /// A site is on the contact branch when d <= this, nm: the exponentially small tails of the
  /// linear solution (|d| ~ 1e-16) must not flip branches from rounding.
  double contact_tolerance = 1e-9;
  /// Progress after each iteration: (iteration, sites that changed branch).
  std::function<void(std::int64_t, std::int64_t)> progress;
  /// After each solve that does not end the iteration: where the solve stands (for checkpoints).
  std::function<void(const SolveProgress&)> on_progress;
};

/// Iterations still to come, estimated from the sites that changed branch after each solve so
/// far (`changes`, one entry per solve): the changes are extrapolated geometrically with the
/// ratio r of the last two (the geometric mean of the last two ratios when there are three) to
/// the first solve with less than one change (the last one: it changes nothing). Empty (unknown)
/// when there are fewer than two entries or the changes did not decrease (r >= 1); 0 when the last
/// solve changed nothing. Capped at `max_remaining`. An estimate for progress lines, never a bound.
std::optional<std::int64_t> remaining_iterations(const std::vector<std::int64_t>& changes,
                                                 std::int64_t max_remaining);

/// Energy terms of a state, eV: bending, tension, substrate (kappa/2 d^2 on contact,
/// k/2 d^2 on adhered, k/2 z*^2 on free sites: V is continuous), load p z; per-site area a^2.
struct Energies {
  double bending = 0, tension = 0, contact = 0, adhesion = 0, load = 0;
  double total() const { return bending + tension + contact + adhesion + load; }
};

struct Solution {
  std::vector<double> z;               ///< nm, per site
  std::vector<Attachment> attachment;  ///< per site, consistent with z when converged
  std::int64_t iterations = 0;         ///< linear solves
  std::int64_t factorizations = 0;     ///< numeric Cholesky factorizations (symbolic: one)
  bool converged = false;              ///< no site changed branch after the last solve
  bool cycled = false;                 ///< an earlier assignment came back (a cycle)
  std::vector<std::int64_t> changes;   ///< sites that changed branch after each solve
  /// max_i |(K z)_i / a^2 + f(d_i) + p|, eV/nm^3, f on the branch d_i falls in: the residual of
  /// the nonlinear equation (zero up to rounding when converged).
  double residual = 0;
  /// ||K' z - b|| / ||b|| of the last linear solve (K' = K + a^2 diag(c)).
  double linear_residual = 0;
  Energies energy;
  std::int64_t contact_sites = 0, adhered_sites = 0, free_sites = 0;
  double solve_seconds = 0;  ///< wall time of factorizations and solves
};

/// Solve from `start` (one branch per site; empty: every site adhered when z* > 0, on the
/// contact branch when z* = 0, i.e. every fuse intact). Throws delam::Error when the linear system
/// is singular (no site on a substrate branch: nothing holds the sheet).
Solution solve(const Grid& g, const Material& m, const std::vector<double>& substrate,
               const SolveOptions& options, std::vector<Attachment> start = {});

/// Continue a solve from `from` (an on_progress state of the same grid, material and substrate):
/// the result equals that of the uninterrupted solve (same branches, iterations and heights).
/// Throws delam::Error when `from` does not have one branch per site.
Solution solve(const Grid& g, const Material& m, const std::vector<double>& substrate,
               const SolveOptions& options, SolveProgress from);

/// The branch d = z - s falls in (tolerance as in SolveOptions).
Attachment branch(double d, const Material& m, double contact_tolerance);

/// Energy terms of heights z under assignment by branch(), eV.
Energies energies(const Grid& g, const Material& m, const std::vector<double>& substrate,
                  const std::vector<double>& z, double contact_tolerance);

}  // namespace delam::scalar
