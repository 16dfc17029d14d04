#pragma once
// Analytic height fields sampled on lattices, as in-memory sheets or LAMMPS data files, for the
// comparison layer's tests.
#include <functional>
#include <string>
#include <vector>

#include "delam/compare/height.hpp"
#include "delam/compare/sheet.hpp"
#include "delam/compare/wrinkles.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::test {

using HeightFn = std::function<double(double x, double y)>;  ///< A -> A

/// A scenario TOML text: sheet of size_nm (open or periodic), the given particles and nuclei
/// (already formatted [[particles]] / [[nuclei]] tables).
std::string scenario_text(const std::string& name, double lx_nm, double ly_nm, bool periodic,
                          const std::string& extra_tables = {}, double lattice_A = 5.0);

/// Particle table text: centre (nm), diameter (nm).
std::string particle_table(double x_nm, double y_nm, double d_nm);
/// Nucleus table text.
std::string nucleus_table(double x0, double y0, double x1, double y1, double width_nm);

/// Sample z = z0 + f(x, y) on the scenario's coarse lattice (ids 1..N in lattice order).
compare::SheetState coarse_sheet(const scenario::Scenario& s, const HeightFn& f, double z0 = 1.0);

/// Sample on a graphene honeycomb (armchair along x, a_cc = 1.42 A) covering the scenario's sheet.
compare::SheetState graphene_sheet(const scenario::Scenario& s, const HeightFn& f,
                                   double z0 = 1.12);

/// The sheet as a LAMMPS data file (atom_style atomic; periodic sheets wrapped with image flags).
io::LammpsData sheet_data(const compare::SheetState& sheet, const scenario::Scenario& s);

/// Distance from (x, y) to the segment (ax, ay)-(bx, by), A.
double segment_distance(double x, double y, double ax, double ay, double bx, double by);

/// Gaussian ridge of height H and width sigma around a segment: H exp(-d^2 / (2 sigma^2)).
HeightFn gaussian_ridge(double ax, double ay, double bx, double by, double H, double sigma);

/// Two nuclei pointing at each other, offset in y, with the wrinkles grown from their ends:
/// passing each other (avoiding) or meeting at the origin (joined). Nucleus k: from (-+30, -+4)
/// to (-+10, -+4) nm.
HeightFn nucleus_pair_field(bool joined);

/// Tent of a particle of radius R centred at (cx, cy): the spherical cap inside R, then a
/// Gaussian fall-off of width w, A.
double tent(double x, double y, double cx, double cy, double R, double w);

/// The whole pipeline on an in-memory sheet: triangulation, measured z_conformed, height field
/// on the scenario grid, wrinkle metrics.
struct Measured {
  compare::ConformedLevel conformed;
  compare::HeightField field;
  compare::WrinkleMetrics wrinkles;
};
Measured measure(const compare::SheetState& sheet, const scenario::Scenario& s,
                 const compare::WrinkleOptions& o = {}, double spacing_A = 5.0);

}  // namespace delam::test
