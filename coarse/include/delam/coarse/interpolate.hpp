#pragma once
// A sheet state carried from one CG lattice to another (`delam coarse run --from`): the
// positions of a run on lattice S interpolated onto the sites of lattice T of the same sheet.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "delam/common/vec3.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::coarse {

/// Where a target site fell outside the source sheet by more than the allowed margin.
struct CoverageGap {
  int site = 0;         ///< target site index
  Vec3 reference;       ///< its flat position, A
  double distance = 0;  ///< from the source's triangulated sheet, A
};

/// Positions x_T (A, size T.count()) of the target lattice's sites from the state x_S (A,
/// unwrapped, size S.count()) of the source lattice. Both lattices are the flat, origin-centred
/// point sets of scenario::SheetLattice (reference positions R); the source's piecewise-linear
/// displacement u = x_S - R_S (P1 on its lattice triangles, across the seams when periodic) is
/// evaluated at each target site's reference position P:
///   x_T.xy = P.xy + sum_k w_k u_k.xy,   x_T.z = sum_k w_k x_S,k.z,
/// w the barycentric weights of P in the source triangle holding it. A target site outside the
/// source sheet by at most `margin` A (the half-spacing notches of an open lattice's zig-zag
/// edges, the rounding of nx, ny) takes the clamped weights of the nearest triangle; one farther
/// out is a coverage gap: returned instead of the positions (the first such site). Interpolating
/// a lattice onto itself is the identity (to rounding: P + (x - R) with P = R).
/// Periodic lattices need the same box (S.size_x() = T.size_x(), same for y, to 1e-6 A) and
/// must both be periodic or both open; the caller checks that (sheets_compatible).
struct InterpolatedState {
  std::vector<Vec3> x;
  std::optional<CoverageGap> gap;
};
InterpolatedState interpolate_sheet(const scenario::SheetLattice& source,
                                    std::span<const Vec3> x_source,
                                    const scenario::SheetLattice& target, double margin);

/// Empty when a state of `source` can be carried onto `target`, else why not (one phrase):
/// open vs periodic, or periodic boxes of different size.
std::string sheets_compatible(const scenario::SheetLattice& source,
                              const scenario::SheetLattice& target);

}  // namespace delam::coarse
