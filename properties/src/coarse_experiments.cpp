// The CG experiments: natively (build_model + evaluate_reference + FIRE) and on the exported deck
// (coarse::to_lammps_data + format_model_lmp, driven by a LAMMPS input written here).
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "delam/coarse/constants.hpp"
#include "delam/coarse/lammps_files.hpp"
#include "delam/coarse/minimize.hpp"
#include "delam/coarse/model.hpp"
#include "delam/coarse/topology.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/format.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/properties/experiments.hpp"
#include "delam/scenario/lattice.hpp"
#include "lammps_runner.hpp"

namespace delam::properties {
namespace fs = std::filesystem;
namespace {

/// Height of the sheet in the internal (elastic, bending) experiments: far beyond the range of
/// every substrate and adhesion term (the wall reaches r_c = 1 A, an lj wall its cutoff).
constexpr double kFarAbove = 1000.0;

/// The scenario's CG model on a periodic nx x ny cell: no particles, no nuclei. `internal`:
/// the constant adhesion force is switched off (on a periodic sheet it is a rigid translation that
/// a minimiser would follow for ever; the far-away placement removes every other external term).
scenario::Scenario periodic_cell(const scenario::Scenario& s, int nx, int ny, bool internal) {
  scenario::Scenario c = s;
  const double a = coarse::derive_constants(s).lattice;  // c x lattice
  c.sheet.boundary = scenario::Boundary::periodic;
  c.sheet.size_nm = {nx * a / 10, ny * a * std::sqrt(3.0) / 2 / 10};
  c.particles.clear();
  c.particle_field.reset();
  c.nuclei.clear();
  if (internal) c.coarse.adhesion_force = 0;
  return c;
}

coarse::System flat_system(const scenario::Scenario& c, double z) {
  const scenario::SheetLattice lat = scenario::coarse_lattice(c);
  coarse::System sys;
  sys.topology = coarse::build_sheet_topology(lat);
  sys.state.resize(static_cast<std::size_t>(lat.count()));
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) sys.state.x[lat.index(i, j)] = lat.position(i, j, z);
  sys.ids.resize(sys.state.x.size());
  for (std::size_t i = 0; i < sys.ids.size(); ++i) sys.ids[i] = static_cast<std::int64_t>(i) + 1;
  sys.model = coarse::build_model(c, lat, sys.state.x);
  // sys.lattice stays empty: every force below comes from evaluate_reference.
  return sys;
}

/// The flat cell rolled about the y axis into a cylinder of circumference Lx (radius Lx / 2 pi),
/// axis at height kFarAbove + R: the same topology, in-plane periodic box (every bond is short,
/// so the minimum image never reaches across the cylinder).
coarse::System cylinder_system(const scenario::Scenario& c) {
  coarse::System sys = flat_system(c, 0);
  const double lx = sys.model.box.lx(), r = lx / (2 * std::numbers::pi);
  for (Vec3& p : sys.state.x) {
    const double phi = 2 * std::numbers::pi * p.x / lx;
    p = {r * std::sin(phi), p.y, kFarAbove + r + r * std::cos(phi)};
  }
  return sys;
}

double internal_energy(const coarse::Energies& e) { return e.bond + e.improper; }

void strain_box(coarse::System& sys, double exx, double eyy) {
  auto& b = sys.model.box;
  const Vec3 lo = b.lo, hi = b.hi;
  const double cx = 0.5 * (lo.x + hi.x), cy = 0.5 * (lo.y + hi.y);
  b.lo.x = cx + (lo.x - cx) * (1 + exx);
  b.hi.x = cx + (hi.x - cx) * (1 + exx);
  b.lo.y = cy + (lo.y - cy) * (1 + eyy);
  b.hi.y = cy + (hi.y - cy) * (1 + eyy);
  for (Vec3& p : sys.state.x) {  // LAMMPS' remap: through the box-fractional coordinates
    p.x = b.lo.x + (p.x - lo.x) / (hi.x - lo.x) * (b.hi.x - b.lo.x);
    p.y = b.lo.y + (p.y - lo.y) / (hi.y - lo.y) * (b.hi.y - b.lo.y);
  }
}

coarse::FireResult relax(coarse::System& sys, const ExperimentOptions& o) {
  coarse::FireOptions f;
  f.force_tolerance = o.fire_tolerance;
  f.quiet = true;
  f.threads = 1;
  f.max_iterations = 2000000;
  coarse::FireResult r = coarse::minimize_fire(sys, f);
  if (!r.converged)
    throw Error(
        fmt::format("CG relaxation did not converge: max |F| {:.3g} eV/A after {} "
                    "iterations",
                    r.max_force, r.iterations));
  return r;
}

double mean_radius(const std::vector<Vec3>& x) {
  double cx = 0, cz = 0;
  for (const Vec3& p : x) cx += p.x, cz += p.z;
  cx /= static_cast<double>(x.size());
  cz /= static_cast<double>(x.size());
  double r = 0;
  for (const Vec3& p : x) r += std::hypot(p.x - cx, p.z - cz);
  return r / static_cast<double>(x.size());
}

std::string cell_label(int nx, int ny) { return fmt::format("{} x {} CG particles", nx, ny); }

void write_deck(const scenario::Scenario& c, const coarse::System& sys, const fs::path& dir,
                const std::string& title) {
  fs::create_directories(dir);
  write_file_atomically(dir / "sheet.data",
                        io::format_lammps_data(coarse::to_lammps_data(sys, title)));
  write_file_atomically(dir / "model.lmp", coarse::format_model_lmp(c, sys));
}

/// One LAMMPS block per state: fresh from the data file, box changed, minimised, energies printed.
std::string minimise_block(const std::string& tag, const std::string& change_box) {
  fmt::memory_buffer b;
  append(b, "clear\nvariable        data index sheet.data\ninclude         model.lmp\n");
  if (!change_box.empty()) append(b, "change_box      all {} remap units box\n", change_box);
  append(b, "thermo_modify   norm no\nmin_style       cg\n");
  append(b, "minimize        0.0 1.0e-10 100000 1000000\nrun             0\n");
  append(b,
         "variable        cx equal xcm(all,x)\nvariable        cz equal xcm(all,z)\n"
         "variable        rr atom sqrt((x-v_cx)^2+(z-v_cz)^2)\n"
         "compute         rmean all reduce ave v_rr\nthermo_style    custom step pe ebond eimp "
         "c_rmean fnorm\nrun             0\n");
  append(b,
         "print           \"{} $(ebond:%.17g) $(eimp:%.17g) $(c_rmean:%.17g) $(fnorm:%.3e)\"\n\n",
         tag);
  return fmt::to_string(b);
}

}  // namespace

double coarse_particle_area(const scenario::Scenario& s) {
  const double a = coarse::derive_constants(s).lattice;
  return std::sqrt(3.0) / 2 * a * a;
}

ElasticExperiment coarse_elastic(const scenario::Scenario& s, const ExperimentOptions& o) {
  const auto c = periodic_cell(s, o.coarse_cell, o.coarse_cell, true);
  ElasticExperiment ex;
  ex.cell = cell_label(o.coarse_cell, o.coarse_cell);
  ex.strain = o.strain;
  ex.points = strain_stencil(o.strain);
  const coarse::System flat = flat_system(c, kFarAbove);
  ex.atoms = static_cast<int>(flat.state.x.size());
  ex.area = flat.model.box.lx() * flat.model.box.ly();
  double e0 = 0;
  for (std::size_t k = 0; k < ex.points.size(); ++k) {
    coarse::System sys = flat;
    strain_box(sys, ex.points[k].exx, ex.points[k].eyy);
    const double e = internal_energy(relax(sys, o).energy);
    if (k == 0) e0 = e;
    ex.points[k].energy_per_area = (e - e0) / ex.area;
  }
  ex.constants = elastic_from_stencil(ex.points, o.strain);
  return ex;
}

BendingExperiment coarse_bending(const scenario::Scenario& s, const ExperimentOptions& o) {
  BendingExperiment ex;
  ex.geometry = fmt::format(
      "flat periodic CG cell rolled about y into a closed cylinder (circumference along the "
      "rows, x), {} rows along the axis, fixed axial period, FIRE to max |F| < {} eV/A",
      o.coarse_tube_rows, o.fire_tolerance);
  for (int nx : o.coarse_tubes) {
    const auto c = periodic_cell(s, nx, o.coarse_tube_rows, true);
    coarse::System sys = cylinder_system(c);
    const double area = sys.model.box.lx() * sys.model.box.ly();
    const double e = internal_energy(relax(sys, o).energy);
    ex.points.push_back({mean_radius(sys.state.x), e / area, static_cast<int>(sys.state.x.size()),
                         fmt::format("nx = {}", nx)});
    if (o.progress) o.progress(fmt::format("coarse cylinder nx = {} done", nx));
  }
  ex.fit = fit_bending(ex.points);
  return ex;
}

AdhesionExperiment coarse_adhesion(const scenario::Scenario& s,
                                   const std::vector<double>& heights) {
  const auto c = periodic_cell(s, 4, 4, false);
  coarse::System sys = flat_system(c, heights.front());
  AdhesionExperiment ex;
  ex.method =
      "flat periodic CG cell (4 x 4) at height h, evaluate_reference: every substrate and "
      "adhesion term of [coarse] (bonds and bending are zero on the flat sheet)";
  const double per_area = 1.0 / (static_cast<double>(sys.state.x.size()) * coarse_particle_area(s));
  std::vector<Vec3> f(sys.state.x.size());
  auto energy = [&](double h) {
    for (Vec3& p : sys.state.x) p.z = h;
    coarse::EvalOptions opt;
    opt.damping = false;
    return coarse::evaluate_reference(sys, f, opt).energy.potential() * per_area;
  };
  for (double h : heights) ex.curve.push_back({h, energy(h)});
  ex.analysis = analyse_adhesion(ex.curve);
  // The CG terms have kinks (the harmonic wall ends at r_c): refine the minimum on the model
  // itself by golden-section search between the neighbours of the lowest sample.
  std::size_t k = 0;
  for (std::size_t i = 1; i < ex.curve.size(); ++i)
    if (ex.curve[i].energy_per_area < ex.curve[k].energy_per_area) k = i;
  double lo = ex.curve[k > 0 ? k - 1 : k].height,
         hi = ex.curve[std::min(k + 1, ex.curve.size() - 1)].height;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (energy(a) < energy(b))
      hi = b;
    else
      lo = a;
  }
  ex.analysis.equilibrium_height = 0.5 * (lo + hi);
  ex.analysis.minimum = energy(ex.analysis.equilibrium_height);
  if (ex.analysis.finite) {  // the lj term: Gamma and range from the refined minimum
    const auto refined = ex.analysis;
    ex.analysis = analyse_adhesion(ex.curve);
    ex.analysis.equilibrium_height = refined.equilibrium_height;
    ex.analysis.work += ex.analysis.minimum - refined.minimum;
    ex.analysis.minimum = refined.minimum;
  }
  return ex;
}

ElasticExperiment coarse_lammps_elastic(const scenario::Scenario& s, const ExperimentOptions& o,
                                        const fs::path& dir) {
  const auto c = periodic_cell(s, o.coarse_cell, o.coarse_cell, true);
  const coarse::System flat = flat_system(c, kFarAbove);
  write_deck(c, flat, dir, "delam properties: CG elastic cell (unstrained)");
  ElasticExperiment ex;
  ex.cell = cell_label(o.coarse_cell, o.coarse_cell);
  ex.strain = o.strain;
  ex.points = strain_stencil(o.strain);
  ex.atoms = static_cast<int>(flat.state.x.size());
  ex.area = flat.model.box.lx() * flat.model.box.ly();
  fmt::memory_buffer in;
  append(in,
         "# delam properties: 2D elastic constants of the exported CG deck (model.lmp), nine "
         "strain states\n# run: lmp -in in.elastic.lmp\n\n");
  for (std::size_t k = 0; k < ex.points.size(); ++k) {
    coarse::System sys = flat;
    strain_box(sys, ex.points[k].exx, ex.points[k].eyy);
    const auto& b = sys.model.box;
    append(in, "# state {}: exx = {}, eyy = {}\n", k, ex.points[k].exx, ex.points[k].eyy);
    in.append(minimise_block(fmt::format("delam-state {}", k),
                             fmt::format("x final {:.17g} {:.17g} y final {:.17g} {:.17g}", b.lo.x,
                                         b.hi.x, b.lo.y, b.hi.y)));
  }
  write_file_atomically(dir / "in.elastic.lmp", fmt::to_string(in));
  const auto lines = detail::run_lammps(o.lmp, dir, "in.elastic.lmp");
  double e0 = 0;
  for (std::size_t k = 0; k < ex.points.size(); ++k) {
    const auto v = detail::tagged(lines, fmt::format("delam-state {}", k));
    if (v.size() != 1 || v[0].size() < 2) throw Error("CG deck: missing state energy in output");
    const double e = v[0][0] + v[0][1];
    if (k == 0) e0 = e;
    ex.points[k].energy_per_area = (e - e0) / ex.area;
  }
  ex.constants = elastic_from_stencil(ex.points, o.strain);
  return ex;
}

BendingExperiment coarse_lammps_bending(const scenario::Scenario& s, const ExperimentOptions& o,
                                        const fs::path& dir) {
  BendingExperiment ex;
  ex.geometry = "the native cylinders written as CG decks, LAMMPS min_style cg (ftol 1e-10)";
  for (int nx : o.coarse_tubes) {
    const auto c = periodic_cell(s, nx, o.coarse_tube_rows, true);
    const coarse::System sys = cylinder_system(c);
    const fs::path sub = dir / fmt::format("cylinder-nx{}", nx);
    write_deck(c, sys, sub, fmt::format("delam properties: CG cylinder, {} particles around", nx));
    std::string in =
        "# delam properties: a rolled CG sheet relaxed by the exported deck\n# run: lmp -in "
        "in.cylinder.lmp\n\n" +
        minimise_block("delam-cylinder", "");
    write_file_atomically(sub / "in.cylinder.lmp", in);
    const auto v =
        detail::tagged(detail::run_lammps(o.lmp, sub, "in.cylinder.lmp"), "delam-cylinder");
    if (v.size() != 1 || v[0].size() < 3) throw Error("CG deck: missing cylinder energy in output");
    const double area = sys.model.box.lx() * sys.model.box.ly();
    ex.points.push_back({v[0][2], (v[0][0] + v[0][1]) / area, static_cast<int>(sys.state.x.size()),
                         fmt::format("nx = {}", nx)});
  }
  ex.fit = fit_bending(ex.points);
  return ex;
}

}  // namespace delam::properties
