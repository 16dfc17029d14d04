// AIREBO graphene in LAMMPS: the sheet of models A and B (elastic constants, nanotubes) and the
// adhesion of a flat sheet to model A's LJ wall and model B's frozen Si through the decks' own
// substrate files (atomistic::format_system_lmp / format_substrate_lmp).
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "delam/atomistic/commands.hpp"
#include "delam/atomistic/deck.hpp"
#include "delam/atomistic/setup.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/format.hpp"
#include "delam/properties/experiments.hpp"
#include "lammps_runner.hpp"

namespace delam::properties {
namespace fs = std::filesystem;
namespace {

/// Positions of a periodic nx x ny graphene cell exactly as atomistic::build_setup places them
/// (rectangular 4-atom cell, a_x = 3d along x = armchair, a_y = sqrt(3) d; no atom on a face).
std::vector<Vec3> graphene_cell(double d, int nx, int ny) {
  const double ax = 3 * d, ay = std::sqrt(3.0) * d, lx = nx * ax, ly = ny * ay;
  const double basis[4][2] = {{0, 0}, {d, 0}, {1.5 * d, ay / 2}, {2.5 * d, ay / 2}};
  const double x0 = -lx / 2 + d / 4, y0 = -ly / 2 + ay / 4;
  std::vector<Vec3> x;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (const auto& b : basis) x.push_back({x0 + i * ax + b[0], y0 + j * ay + b[1], 0.0});
  return x;
}

void write_atomic_data(const fs::path& file, const std::string& title, const std::vector<Vec3>& x,
                       const Vec3& lo, const Vec3& hi) {
  fmt::memory_buffer b;
  append(b, "{}\n\n{} atoms\n1 atom types\n\n", title, x.size());
  append(b, "{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n", lo.x,
         hi.x, lo.y, hi.y, lo.z, hi.z);
  append(b, "Masses\n\n1 {}\n\nAtoms # atomic\n\n", atomistic::kCarbonMass);
  for (std::size_t n = 0; n < x.size(); ++n)
    append(b, "{} 1 {:.17g} {:.17g} {:.17g}\n", n + 1, x[n].x, x[n].y, x[n].z);
  write_file_atomically(file, fmt::to_string(b));
}

fs::path potential_file(const ExperimentOptions& o, const char* name) {
  const fs::path p = atomistic::potential_directory(o.potentials) / name;
  if (!fs::exists(p)) throw Error(fmt::format("potential file {} not found", p.string()));
  return p;
}

std::string airebo_system(const char* boundary, const std::string& data) {
  fmt::memory_buffer b;
  append(b, "units           metal\natom_style      atomic\nboundary        {}\n", boundary);
  append(b, "atom_modify     map array\nread_data       {}\n", data);
  append(b, "pair_style      airebo 3.0 1 1\npair_coeff      * * CH.airebo C\n");
  append(b, "neighbor        2.0 bin\nneigh_modify    delay 0 every 1 check yes\n");
  append(b, "thermo_style    custom step pe pxx pyy lx ly lz fnorm\nthermo_modify   norm no\n");
  append(b, "min_style       cg\n");
  return fmt::to_string(b);
}

/// The scenario with a flat periodic sheet of nx x ny cells and no particles, for the decks.
scenario::Scenario flat_periodic(const scenario::Scenario& s, scenario::AtomisticModel model,
                                 int nx, int ny) {
  scenario::Scenario c = s;
  const double d = s.atomistic.bond_length;
  c.sheet.boundary = scenario::Boundary::periodic;
  c.sheet.layers = 1;
  c.sheet.size_nm = {nx * 3 * d / 10, ny * std::sqrt(3.0) * d / 10};
  c.particles.clear();
  c.particle_field.reset();
  c.nuclei.clear();
  c.atomistic.model = model;
  return c;
}

}  // namespace

double graphene_density(const scenario::Scenario& s) {
  const double d = s.atomistic.bond_length;
  return 4 / (3 * std::sqrt(3.0) * d * d);
}

ElasticExperiment airebo_elastic(const scenario::Scenario& s, const ExperimentOptions& o,
                                 std::array<int, 2> cells, const fs::path& dir,
                                 AireboReference* reference) {
  fs::create_directories(dir);
  fs::copy_file(potential_file(o, "CH.airebo"), dir / "CH.airebo",
                fs::copy_options::overwrite_existing);
  const double d = s.atomistic.bond_length;
  const auto x = graphene_cell(d, cells[0], cells[1]);
  const double lx = cells[0] * 3 * d, ly = cells[1] * std::sqrt(3.0) * d;
  write_atomic_data(dir / "sheet.data",
                    fmt::format("delam properties: periodic graphene {} x {} cells, d = {} A",
                                cells[0], cells[1], d),
                    x, {-lx / 2, -ly / 2, -5}, {lx / 2, ly / 2, 5});
  ElasticExperiment ex;
  ex.cell = fmt::format("{} x {} rectangular cells", cells[0], cells[1]);
  ex.atoms = static_cast<int>(x.size());
  ex.strain = o.strain;
  ex.points = strain_stencil(o.strain);
  fmt::memory_buffer in;
  append(in,
         "# delam properties: 2D elastic constants of AIREBO graphene ({}), x = armchair\n"
         "# (1) the reference: box relaxed to zero in-plane stress, then minimised at fixed box\n"
         "# (2) nine strained states (change_box ... remap), each minimised at fixed box\n"
         "# run: lmp -in in.elastic.lmp\n\n",
         ex.cell);
  in.append(airebo_system("p p m", "sheet.data"));
  for (int cycle = 0; cycle < 3; ++cycle)
    append(in,
           "fix             relax all box/relax x 0.0 y 0.0 couple none vmax 0.001\n"
           "minimize        0.0 1.0e-10 10000 100000\nunfix           relax\n");
  append(in, "minimize        0.0 1.0e-10 10000 100000\nrun             0\n");
  append(in,
         "print           \"delam-reference $(lx:%.17g) $(ly:%.17g) $(pe:%.17g) $(pxx:%.10g) "
         "$(pyy:%.10g) $(lz:%.17g) $(atoms)\"\n");
  append(in, "write_data      reference.data\n\n");
  for (std::size_t k = 0; k < ex.points.size(); ++k) {
    append(in, "# state {}: exx = {}, eyy = {}\nclear\n", k, ex.points[k].exx, ex.points[k].eyy);
    in.append(airebo_system("p p m", "reference.data"));
    append(in, "change_box      all x scale {:.17g} y scale {:.17g} remap\n", 1 + ex.points[k].exx,
           1 + ex.points[k].eyy);
    append(in, "minimize        0.0 1.0e-10 10000 100000\nrun             0\n");
    append(in, "print           \"delam-state {} $(pe:%.17g) $(fnorm:%.3e)\"\n\n", k);
  }
  write_file_atomically(dir / "in.elastic.lmp", fmt::to_string(in));
  const auto lines = detail::run_lammps(o.lmp, dir, "in.elastic.lmp");
  const auto ref = detail::tagged(lines, "delam-reference");
  if (ref.size() != 1 || ref[0].size() != 7) throw Error("AIREBO elastic: no reference line");
  const auto& r = ref[0];
  ex.area = r[0] * r[1];
  // 2D stress = -p lz (bar A -> N/m: 1e5 Pa x 1e-10 m)
  ex.residual_stress_N_per_m[0] = -r[3] * r[5] * 1e-5;
  ex.residual_stress_N_per_m[1] = -r[4] * r[5] * 1e-5;
  if (reference) *reference = {r[0], r[1], r[2] / r[6], static_cast<int>(r[6])};
  double e0 = 0;
  for (std::size_t k = 0; k < ex.points.size(); ++k) {
    const auto v = detail::tagged(lines, fmt::format("delam-state {}", k));
    if (v.size() != 1 || v[0].empty()) throw Error("AIREBO elastic: missing state energy");
    if (k == 0) e0 = v[0][0];
    ex.points[k].energy_per_area = (v[0][0] - e0) / ex.area;
  }
  ex.constants = elastic_from_stencil(ex.points, o.strain);
  return ex;
}

BendingExperiment airebo_bending(const scenario::Scenario& s, const ExperimentOptions& o,
                                 const AireboReference& flat, const fs::path& dir) {
  fs::create_directories(dir);
  fs::copy_file(potential_file(o, "CH.airebo"), dir / "CH.airebo",
                fs::copy_options::overwrite_existing);
  const double d = s.atomistic.bond_length;
  // relaxed cell lengths of the flat reference (isotropic for the honeycomb at zero stress)
  const double scale_x = flat.lx / (3 * d * std::round(flat.lx / (3 * d)));
  const double scale_y =
      flat.ly / (std::sqrt(3.0) * d * std::round(flat.ly / (std::sqrt(3.0) * d)));
  const double area_per_atom = flat.lx * flat.ly / flat.atoms;
  BendingExperiment ex;
  ex.geometry = fmt::format(
      "(n,n) armchair nanotubes: the relaxed flat cell (x = armchair) rolled about y, {} cells "
      "along the axis at the flat sheet's relaxed period, minimised (cg, ftol 1e-8) at fixed box",
      o.airebo_tube_cells);
  fmt::memory_buffer in;
  append(in,
         "# delam properties: AIREBO nanotubes, energy relative to the flat sheet\n"
         "# run: lmp -in in.tubes.lmp\n\n");
  for (int n : o.airebo_tubes) {
    auto x = graphene_cell(d, n, o.airebo_tube_cells);
    const double c = n * 3 * d * scale_x, ly = o.airebo_tube_cells * std::sqrt(3.0) * d * scale_y;
    const double r0 = c / (2 * std::numbers::pi);
    for (Vec3& p : x) {
      const double phi = 2 * std::numbers::pi * p.x * scale_x / c;
      p = {r0 * std::sin(phi), p.y * scale_y, r0 * std::cos(phi)};
    }
    const double half = r0 + 20;
    const std::string data = fmt::format("tube-{}-{}.data", n, n);
    write_atomic_data(dir / data, fmt::format("delam properties: ({},{}) AIREBO nanotube", n, n), x,
                      {-half, -ly / 2, -half}, {half, ly / 2, half});
    append(in, "# ({0},{0}) tube, start radius {1:.6f} A\nclear\n", n, r0);
    in.append(airebo_system("f p f", data));
    append(in,
           "minimize        0.0 1.0e-8 20000 200000\nrun             0\n"
           "variable        cx equal xcm(all,x)\nvariable        cz equal xcm(all,z)\n"
           "variable        rr atom sqrt((x-v_cx)^2+(z-v_cz)^2)\n"
           "compute         rmean all reduce ave v_rr\nthermo_style    custom step pe c_rmean "
           "fnorm\nrun             0\n");
    append(in, "print           \"delam-tube {} $(pe:%.17g) $(c_rmean:%.17g) $(atoms)\"\n\n", n);
  }
  write_file_atomically(dir / "in.tubes.lmp", fmt::to_string(in));
  const auto lines = detail::run_lammps(o.lmp, dir, "in.tubes.lmp");
  for (int n : o.airebo_tubes) {
    const auto v = detail::tagged(lines, fmt::format("delam-tube {}", n));
    if (v.size() != 1 || v[0].size() != 3) throw Error("AIREBO tubes: missing tube line");
    const double atoms = v[0][2];
    ex.points.push_back({v[0][1],
                         (v[0][0] - atoms * flat.energy_per_atom) / (atoms * area_per_atom),
                         static_cast<int>(atoms), fmt::format("({},{}) armchair", n, n)});
  }
  ex.fit = fit_bending(ex.points);
  return ex;
}

namespace {

/// Heights scan through the deck: start.data, system.lmp, substrate.lmp from atomistic/, then
/// `set group sheet z h` + `run 0` per height.
std::vector<std::string> scan_deck(const scenario::Scenario& c, const ExperimentOptions& o,
                                   const std::vector<double>& heights, const fs::path& dir,
                                   bool model_a, double* area,
                                   const std::vector<std::array<double, 2>>& shifts = {},
                                   const std::vector<double>& shift_heights = {}) {
  fs::create_directories(dir);
  const atomistic::AtomisticSetup set = atomistic::build_setup(c);
  *area = set.lattice.size_x() * set.lattice.size_y();
  atomistic::write_data_file(dir / atomistic::RunFiles::start_data, set,
                             "delam properties: flat periodic sheet for the adhesion scan");
  fs::copy_file(potential_file(o, "CH.airebo"), dir / atomistic::RunFiles::airebo,
                fs::copy_options::overwrite_existing);
  if (!model_a)
    write_file_atomically(dir / atomistic::RunFiles::tersoff,
                          atomistic::derived_tersoff_file(potential_file(o, "SiC.tersoff")));
  write_file_atomically(dir / atomistic::RunFiles::system,
                        atomistic::format_system_lmp(c, set, dir.filename().string()));
  write_file_atomically(dir / atomistic::RunFiles::substrate,
                        atomistic::format_substrate_lmp(c, set, dir.filename().string()));
  fmt::memory_buffer in;
  append(in,
         "# delam properties: energy of a rigid flat sheet at height h above the flat substrate "
         "(model {})\n# through the deck's own system.lmp and substrate.lmp; run: lmp -in "
         "in.adhesion.lmp\n\n",
         model_a ? "A" : "B");
  append(in, "variable        data index {}\ninclude         {}\ninclude         {}\n",
         atomistic::RunFiles::start_data, atomistic::RunFiles::system,
         atomistic::RunFiles::substrate);
  // the total z force on the sheet (AIREBO's internal forces sum to zero): the wall's force;
  // fix wall/region's own scalar and vector are stale in this LAMMPS build (README)
  append(in, "compute         fz_sheet sheet reduce sum fz\n");
  append(in, "thermo_style    custom step pe v_e_substrate c_fz_sheet\nthermo_modify   norm no\n");
  for (std::size_t k = 0; k < heights.size(); ++k) {
    append(in, "set             group sheet z {:.17g}\nrun             0 post no\n", heights[k]);
    if (model_a)
      append(in,
             "print           \"delam-height {} $(v_e_substrate:%.17g) $(c_fz_sheet:%.17g) "
             "$(pe:%.17g)\"\n",
             k);
    else
      append(in, "print           \"delam-height {} $(v_e_substrate:%.17g) $(pe:%.17g)\"\n", k);
  }
  // other lateral registries of the rigid sheet (model B: the Si surface is not uniform)
  for (std::size_t r = 0; r < shifts.size(); ++r) {
    append(in, "# registry {}: the sheet shifted in-plane by ({}, {}) A from the start\n", r + 1,
           shifts[r][0], shifts[r][1]);
    append(in, "displace_atoms  sheet move {:.17g} {:.17g} 0 units box\n",
           shifts[r][0] - (r > 0 ? shifts[r - 1][0] : 0.0),
           shifts[r][1] - (r > 0 ? shifts[r - 1][1] : 0.0));
    for (std::size_t k = 0; k < shift_heights.size(); ++k) {
      append(in, "set             group sheet z {:.17g}\nrun             0 post no\n",
             shift_heights[k]);
      append(in, "print           \"delam-registry {} {} $(v_e_substrate:%.17g)\"\n", r + 1, k);
    }
  }
  write_file_atomically(dir / "in.adhesion.lmp", fmt::to_string(in));
  return detail::run_lammps(o.lmp, dir, "in.adhesion.lmp");
}

}  // namespace

AdhesionExperiment model_a_adhesion(const scenario::Scenario& s, const ExperimentOptions& o,
                                    const std::vector<double>& heights, const fs::path& dir) {
  const auto c = flat_periodic(s, scenario::AtomisticModel::lj_wall, o.airebo_cells[0][0],
                               o.airebo_cells[0][1]);
  double area = 0;
  const auto lines = scan_deck(c, o, heights, dir, true, &area);
  AdhesionExperiment ex;
  ex.method = fmt::format(
      "rigid flat AIREBO sheet ({} x {} cells) at height h, the deck's fix wall/region lj126 "
      "(eps {} eV, sigma {} A, cutoff {} A), energy from the deck's per-atom e_substrate, run 0",
      o.airebo_cells[0][0], o.airebo_cells[0][1], s.atomistic.lj.epsilon, s.atomistic.lj.sigma,
      s.atomistic.lj.cutoff);
  const double rho = graphene_density(s);
  const auto& lj = s.atomistic.lj;
  for (std::size_t k = 0; k < heights.size(); ++k) {
    const auto v = detail::tagged(lines, fmt::format("delam-height {}", k));
    if (v.size() != 1 || v[0].size() != 3) throw Error("model A scan: missing height line");
    ex.curve.push_back({heights[k], v[0][0] / area});
    ex.fix_force_per_area.push_back(v[0][1] / area);
    ex.closed_form.push_back(rho * lj126_wall(heights[k], lj.epsilon, lj.sigma, lj.cutoff));
  }
  ex.analysis = analyse_adhesion(ex.curve);
  return ex;
}

AdhesionExperiment model_b_adhesion(const scenario::Scenario& s, const ExperimentOptions& o,
                                    const std::vector<double>& heights, const fs::path& dir) {
  // 9 x 9 cells (37.7 x 21.8 A) fit 7 x 4 Si cells with 0.8 % / 0.2 % strain (atomistic's
  // commensurate box search, max_strain 1 %)
  const auto c = flat_periodic(s, scenario::AtomisticModel::silicon, 9, 9);
  double area = 0;
  // three more registries: shifts of a quarter Si cell (the surface atoms' spacing is a/sqrt2),
  // scanned through the well only
  const double a = s.atomistic.silicon.lattice;
  const std::vector<std::array<double, 2>> shifts{{{a / 4, 0}}, {{0, a / 4}}, {{a / 4, a / 4}}};
  std::vector<double> well;
  for (double h = 1.4; h <= 2.5 + 1e-9; h += 0.02) well.push_back(h);
  const auto lines = scan_deck(c, o, heights, dir, false, &area, shifts, well);
  AdhesionExperiment ex;
  ex.method =
      "rigid flat AIREBO sheet (9 x 9 cells) at height h above the top atomic layer of the "
      "deck's frozen Si(001) slab (commensurate periodic cell, one lateral registry), C-Si "
      "Tersoff energy e_substrate from the deck, run 0";
  for (std::size_t k = 0; k < heights.size(); ++k) {
    const auto v = detail::tagged(lines, fmt::format("delam-height {}", k));
    if (v.size() != 1 || v[0].size() != 2) throw Error("model B scan: missing height line");
    ex.curve.push_back({heights[k], v[0][0] / area});
  }
  ex.analysis = analyse_adhesion(ex.curve);
  for (std::size_t r = 0; r < shifts.size(); ++r) {
    std::vector<AdhesionPoint> curve;
    for (std::size_t k = 0; k < well.size(); ++k) {
      const auto v = detail::tagged(lines, fmt::format("delam-registry {} {}", r + 1, k));
      if (v.size() != 1 || v[0].size() != 1) throw Error("model B scan: missing registry line");
      curve.push_back({well[k], v[0][0] / area});
    }
    // the far end of the registry scan is inside the well's tail: Gamma from the main curve's
    // far value (zero: out of Tersoff range), the minimum from this registry
    const auto a_r = analyse_adhesion(curve);
    ex.registries.push_back({shifts[r][0], shifts[r][1],
                             ex.curve.back().energy_per_area - a_r.minimum,
                             a_r.equilibrium_height});
  }
  return ex;
}

}  // namespace delam::properties
