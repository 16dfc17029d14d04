#pragma once
// Height fields h = z - z_conformed on the scenario grid, the conformed level, edge contraction
// and centroid drift of open sheets.
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "delam/compare/grid.hpp"
#include "delam/compare/sheet.hpp"
#include "delam/compare/surface.hpp"

namespace delam::compare {

struct ConformedOptions {
  /// Atoms closer than R + margin (in-plane) to a particle centre are not used, A; < 0: max(2R, 20
  /// A).
  double particle_margin_A = -1;
  double percentile = 5;  ///< the low percentile of the far atoms' z that locates the contact level
  double band_A = 1.0;    ///< atoms within this of that percentile form the conformed level
  std::optional<double> fixed_A;  ///< use this value instead of measuring
};

/// z_conformed: the sheet's level where it lies on the substrate, measured from the run as the
/// median z of the atoms that are (a) away from every particle (in-plane distance > R + margin)
/// and (b) within band_A of the percentile-th percentile of those atoms' z. contact_fraction is
/// the share of far atoms at that level (a sheet that does not touch the substrate has a small
/// one; reports flag < 0.25).
/// Attachment is measured in every case (also with fixed_A): the sheet is attached when some of
/// its atoms lie within contact_range_A of the substrate plane z = 0 (coarse: wall_cutoff +
/// 0.5 A; atomistic: the protocol's contact_distance). A sheet that is not attached (a tent on
/// the particles) has no conformed level: without fixed_A, z_A is then the substrate plane 0.
struct ConformedLevel {
  double z_A = 0;
  std::size_t atoms_used = 0;
  double contact_fraction = 0;
  std::string method;
  double measured_z_A = 0;       ///< the level measured from the atoms (also with fixed_A)
  double lowest_A = 0;           ///< lowest sheet atom, A above the substrate plane
  double contact_range_A = 0;    ///< substrate contact range used for `attached`
  double attached_fraction = 0;  ///< share of the sheet atoms within contact_range_A
  bool attached = true;
};
ConformedLevel measure_z_conformed(const SheetState& sheet, const scenario::Scenario& s,
                                   const ConformedOptions& o = {});

/// Edge contraction of open sheets: for each edge (x-, x+, y-, y+) the outermost atom coordinate
/// in 1 nm bins along the edge (middle 80 % of it), median over bins, for the run and for its
/// reference positions; contraction = inward displacement, nm. Centroid drift = mean in-plane
/// position minus the reference's, nm. Without reference positions the nominal edges are the
/// scenario's +-size/2 and the centroid the origin (noted in `reference`).
struct EdgeReport {
  bool applicable = false;                 ///< open sheet
  std::array<double, 4> contraction_nm{};  ///< x-, x+, y-, y+
  std::array<double, 4> measured_A{}, nominal_A{};
  double centroid_drift_x_nm = 0, centroid_drift_y_nm = 0;
  std::string reference;
};
EdgeReport measure_edges(const SheetState& sheet, const scenario::Scenario& s);

/// A height field and the sheet's stress on the grid.
struct HeightField {
  Grid grid;
  Field h;          ///< A, NaN outside the sheet
  Field trace_GPa;  ///< Tr(sigma) = (Sxx + Syy + Szz) / V, GPa; NaN outside or without stress
  Field szz_GPa;    ///< sigma_zz, GPa
  bool has_stress = false;
  double z_conformed_A = 0;
  std::shared_ptr<const SurfaceSampler> sampler;  ///< fields: z (A), trace (GPa), szz (GPa)

  /// Exact values on the triangulation at (x, y) A: h, trace, szz (NaN when no stress).
  bool at(double x, double y, double& h_out, double* trace = nullptr, double* szz = nullptr) const;
  std::size_t valid_cells() const;
};

/// Rasterize the sheet: every grid node covered by a triangle gets h (linear interpolation of
/// z - z_conformed on the triangle; the top surface at folds), the stress trace and sigma_zz
/// from per-atom stress/atom over atom_volume_A3 (bar A^3 / A^3 -> bar, x 1e-4 -> GPa).
HeightField build_height_field(const SheetState& sheet, const Triangulation& tri, const Grid& grid,
                               double z_conformed_A);

}  // namespace delam::compare
