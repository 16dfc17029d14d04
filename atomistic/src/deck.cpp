#include "delam/atomistic/deck.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "deck_parts.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/format.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/version.hpp"
#include "delam/scenario/identity.hpp"

namespace delam::atomistic {
namespace fs = std::filesystem;
using detail::frame_comment;
using detail::header;
using detail::model_a;
using detail::sphere_exprs;
using scenario::AtomisticModel;

namespace {

/// LAMMPS expression for a sphere centre coordinate: images follow the (possibly relaxed) box.
std::string centre_expr(double primary, int shift, const char* length) {
  if (shift == 0) return fmt::format("({})", primary);
  return fmt::format("({}+({})*{})", primary, shift, length);
}

}  // namespace

namespace detail {

bool model_a(const AtomisticSetup& set) { return set.model == AtomisticModel::lj_wall; }

std::vector<SphereExpr> sphere_exprs(const AtomisticSetup& set) {
  std::vector<SphereExpr> out;
  std::vector<int> images_of(set.primary_spheres(), 0);
  for (const Sphere& sp : set.spheres) {
    const Sphere& primary = set.spheres[static_cast<std::size_t>(sp.particle)];
    SphereExpr e;
    e.x = centre_expr(primary.center.x, sp.shift_x, "lx");
    e.y = centre_expr(primary.center.y, sp.shift_y, "ly");
    e.z = sp.center.z;
    e.r = sp.radius;
    e.label = sp.image ? fmt::format("particle{}_image{}", sp.particle + 1,
                                     ++images_of[static_cast<std::size_t>(sp.particle)])
                       : fmt::format("particle{}", sp.particle + 1);
    out.push_back(e);
  }
  return out;
}

void header(fmt::memory_buffer& b, const scenario::Scenario& s, std::string_view what) {
  append(b, "# {}\n", what);
  append(b, "# {}\n# written by delam {}\n", scenario_origin(s), version());
}

void frame_comment(fmt::memory_buffer& b, const scenario::Scenario& s, const AtomisticSetup& set) {
  append(b,
         "# Frame: A; origin = sheet centre; x = graphene armchair direction, y = zigzag; the\n");
  append(b, "#   substrate plane is z = 0 ({}). Sheet centre: x = y = 0.\n",
         model_a(set) ? "the LJ wall plane" : "the top (001) atomic layer of the Si slab");
  append(b, "#   Particle layout rotated by {} deg about the origin relative to the lattice:\n",
         s.atomistic.particle_rotation_deg);
  for (const Sphere& sp : set.spheres)
    if (!sp.image)
      append(b, "#   particle {}: centre ({:.6f}, {:.6f}, {:.6f}) A, radius {:.6f} A\n",
             sp.particle + 1, sp.center.x, sp.center.y, sp.center.z, sp.radius);
  if (set.spheres.empty()) append(b, "#   (no particles: a flat substrate)\n");
}

}  // namespace detail

std::string scenario_origin(const scenario::Scenario& s) {
  return fmt::format("scenario {} ({}, fnv1a64 {:016x})", s.name, s.source.string(), s.source_hash);
}

std::string run_command(const std::string& dir_name) {
  return fmt::format("cd {} && lmp -in {}   (or: mpirun -np N lmp -in {})", dir_name,
                     RunFiles::input, RunFiles::input);
}

void write_data_file(const fs::path& file, const AtomisticSetup& set, const std::string& title) {
  AtomicFile out(file);
  fmt::memory_buffer b;
  const bool b_model = !model_a(set);
  append(b, "{}\n\n{} atoms\n{} atom types\n\n", title, set.x.size(), b_model ? 2 : 1);
  append(b, "{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\n", set.box_lo.x, set.box_hi.x,
         set.box_lo.y, set.box_hi.y, set.box_lo.z, set.box_hi.z);
  // The element comments name the types for readers that map types to elements (ase's
  // read_lammps_data with Z_of_type, OVITO, VMD's topotools); LAMMPS ignores them.
  append(b, "Masses\n\n{} {} # C\n", kCarbonType, kCarbonMass);
  if (b_model) append(b, "{} {} # Si\n", kSiliconType, kSiliconMass);
  append(b, "\nAtoms # atomic\n\n");
  constexpr std::size_t kChunk = 1 << 22;
  for (std::size_t n = 0; n < set.x.size(); ++n) {
    const Vec3& p = set.x[n];
    append(b, "{} {} {} {} {}\n", n + 1, set.type[n], p.x, p.y, p.z);
    if (b.size() > kChunk) {
      out.write(std::string_view(b.data(), b.size()));
      b.clear();
    }
  }
  out.write(std::string_view(b.data(), b.size()));
  out.commit();
}

void check_airebo_file(const fs::path& file) {
  const std::string text =
      read_input_file(file, "CH.airebo potential file", kMaxPotentialFileBytes);
  if (text.empty()) throw InputError(file.string(), 0, "AIREBO potential file is empty (0 bytes)");
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    // CH.airebo's content starts with its first parameter (rcmin_CC), a number.
    double value = 0;
    const auto [ptr, ec] = std::from_chars(first.data(), first.data() + first.size(), value);
    if (ec != std::errc() || ptr != first.data() + first.size())
      throw InputError(file.string(), line_number,
                       fmt::format("not an AIREBO potential file: expected its first parameter "
                                   "(a number), found \"{}\"",
                                   first.substr(0, 40)));
    return;
  }
  throw InputError(file.string(), 0,
                   "AIREBO potential file has only comments and blank lines (no parameters)");
}

std::string derived_tersoff_file(const fs::path& stock) {
  const std::string text =
      read_input_file(stock, "stock Tersoff file (model B derives its C-Si potential from it)",
                      kMaxPotentialFileBytes);
  std::istringstream in(text);
  std::vector<std::string> tokens;
  std::string line;
  while (std::getline(in, line)) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    for (std::string w; words >> w;) tokens.push_back(w);
  }
  if (tokens.size() % 17 != 0)
    throw InputError(
        stock.string(), 0,
        fmt::format("{} values do not make whole 17-value Tersoff entries", tokens.size()));
  std::string old_a = "?", old_b = "?";
  for (std::size_t e = 0; e + 17 <= tokens.size(); e += 17)
    if (tokens[e] == "C" && tokens[e + 1] == "C" && tokens[e + 2] == "C") {
      old_b = tokens[e + 12];
      old_a = tokens[e + 16];
    }
  fmt::memory_buffer b;
  append(b, "# Tersoff C-Si for delam model B, derived from {} (Tersoff, PRB 39, 5566 (1989)).\n",
         stock.string());
  append(b,
         "# Written by delam {}. CHANGED: the C C C entry has A = B = 0 (was A = {}, B = {} eV).\n",
         version(), old_a, old_b);
  append(b,
         "# Why: in 'pair_style hybrid/overlay airebo 3.0 1 1 tersoff' both sub-styles see the C "
         "atoms.\n");
  append(b,
         "#   AIREBO owns C-C; zeroing A and B removes the Tersoff C-C bond energy exactly, while "
         "C atoms\n");
  append(b,
         "#   still enter the bond order (zeta) of C-Si bonds as in the full Tersoff C/Si model. "
         "The stock\n");
  append(b,
         "#   file would count C-C twice; plain 'hybrid' would leave C neighbours out of the C-Si "
         "bond order.\n");
  append(b,
         "# Every other entry is copied unchanged. Format per entry: e1 e2 e3 m gamma lambda3 c d "
         "costheta0\n");
  append(b, "#   n beta lambda2 B R D lambda1 A (LAMMPS metal units).\n\n");
  int found = 0;
  bool zeroed = false;
  for (std::size_t e = 0; e < tokens.size(); e += 17) {
    std::vector<std::string> v(tokens.begin() + static_cast<long>(e),
                               tokens.begin() + static_cast<long>(e + 17));
    auto is = [](const std::string& x) { return x == "C" || x == "Si"; };
    if (is(v[0]) && is(v[1]) && is(v[2])) ++found;
    if (v[0] == "C" && v[1] == "C" && v[2] == "C") {
      v[12] = "0.0";  // B
      v[16] = "0.0";  // A
      zeroed = true;
    }
    append(b, "{} {} {}  {} {} {} {} {} {}\n          {} {} {} {} {} {} {} {}\n", v[0], v[1], v[2],
           v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12], v[13], v[14], v[15],
           v[16]);
  }
  if (found != 8 || !zeroed)
    throw InputError(stock.string(), 0,
                     fmt::format("expected the 8 C/Si Tersoff entries, found {}", found));
  return fmt::to_string(b);
}

std::string format_system_lmp(const scenario::Scenario& s, const AtomisticSetup& set,
                              const std::string& dir_name) {
  const bool a = model_a(set);
  fmt::memory_buffer b;
  header(b, s,
         fmt::format("delam atomistic system, model {} ({}); LAMMPS metal units (A, eV, ps)",
                     to_string(set.model),
                     a ? "graphene on an LJ 12-6 wall" : "graphene on frozen crystalline Si"));
  append(b, "# Included by {}; reads the data file ${{data}}. run: {}\n", RunFiles::input,
         run_command(dir_name));
  frame_comment(b, s, set);
  append(b, "\nunits           metal\natom_style      atomic\n");
  append(b, "boundary        {}   # {}\n", set.periodic ? "p p m" : "m m m",
         set.periodic
             ? "sheet commensurate with the box in x, y"
             : "open: shrink-wrapped with a minimum ('s' fails with AIREBO on a flat sheet)");
  append(b, "atom_modify     map array\n");
  append(b, "read_data       ${{data}}\n\n");
  append(b,
         "# C-C: AIREBO (Stuart 2000) with its LJ (cutoff 3 sigma) and torsion terms, Debian "
         "CH.airebo\n");
  if (a) {
    append(b, "pair_style      airebo 3.0 1 1\n");
    append(b, "pair_coeff      * * {} C\n", RunFiles::airebo);
  } else {
    append(b,
           "# C-Si (and the frozen Si-Si): Tersoff 1989 from {}, whose C-C entry is zeroed (see "
           "its header)\n",
           RunFiles::tersoff);
    append(b, "pair_style      hybrid/overlay airebo 3.0 1 1 tersoff\n");
    append(b, "pair_coeff      * * airebo {} C NULL\n", RunFiles::airebo);
    append(b, "pair_coeff      * * tersoff {} C Si\n", RunFiles::tersoff);
  }
  append(b, "neighbor        2.0 bin\nneigh_modify    delay 0 every 1 check yes\n");
  append(b, "timestep        {}   # ps\n\n", s.atomistic.protocol.timestep);
  append(b, "group           sheet type {}\n", kCarbonType);
  if (!a) {
    append(b,
           "group           substrate type {}   # frozen: no integrator or thermostat ever acts on "
           "it\n",
           kSiliconType);
    append(b,
           "compute         e_tersoff all pair tersoff   # C-Si + Si-Si (C-C is zero by "
           "construction)\n");
    append(b, "compute         e_airebo all pair airebo\n");
  }
  append(b, "compute         pe_atom sheet pe/atom\n");
  append(b,
         "compute         e_sheet sheet reduce sum c_pe_atom   # sheet share of the pair energy, "
         "eV\n");
  append(b, "compute         stress sheet stress/atom NULL ke pair   # bar*A^3{}\n",
         a ? "" : " (pair: AIREBO + the C atoms' share of C-Si Tersoff)");
  append(b, "compute         zmin sheet reduce min z\ncompute         zmax sheet reduce max z\n");
  return fmt::to_string(b);
}

std::string format_substrate_lmp(const scenario::Scenario& s, const AtomisticSetup& set,
                                 const std::string& dir_name) {
  fmt::memory_buffer b;
  if (!model_a(set)) {
    header(b, s, "delam atomistic substrate, model B: frozen Si (atoms in the data file)");
    append(b, "# run: {}\n", run_command(dir_name));
    append(b,
           "# Included by {} after stage (i). The Si atoms are never integrated; their Si-Si "
           "Tersoff\n",
           RunFiles::input);
    append(b,
           "# energy is constant and is taken as the reference of e_substrate (C-Si interaction "
           "energy).\n");
    append(
        b,
        "# Si: diamond cubic a = {} A (strain x {:.6f}, y {:.6f}), {} slab + {} particle atoms,\n",
        set.silicon.a, set.silicon.strain_x, set.silicon.strain_y, set.slab_atoms,
        set.particle_atoms);
    append(b, "# top layer at z = 0, bottom layer at z = {:.4f} A.\n", set.silicon.bottom);
    append(b, "thermo_style    custom step pe c_e_tersoff\nrun             0 post no\n");
    append(b,
           "variable        e_sisi equal $(c_e_tersoff)   # frozen Si-Si energy, eV (sheet out of "
           "range)\n");
    append(
        b,
        "variable        e_substrate equal c_e_tersoff-v_e_sisi   # C-Si interaction energy, eV\n");
    return fmt::to_string(b);
  }
  const auto& lj = s.atomistic.lj;
  header(b, s,
         "delam atomistic substrate, model A: LJ 12-6 wall (plane z = 0 plus spherical particles)");
  append(b, "# Included by {} after stage (i). run: {}\n", RunFiles::input, run_command(dir_name));
  append(b,
         "# E(r) = 4 eps [(sigma/r)^12 - (sigma/r)^6] - E(rc) for r < rc, r = distance of a C atom "
         "from\n");
  append(b,
         "# each surface (plane and every sphere), summed: eps = {} eV, sigma = {} A, rc = {} A.\n",
         lj.epsilon, lj.sigma, lj.cutoff);
  append(b,
         "# fix wall/region needs an 'intersect' of the plane and 'side out' spheres: a 'union' "
         "region\n");
  append(b,
         "# silently drops the plane force in this LAMMPS. Its f_substrate energy is stale here, "
         "so the\n");
  append(b, "# energy is recomputed per atom (e_wall_atom) and reported as v_e_substrate.\n");
  append(b,
         "# Periodic images of the spheres are explicit regions placed with the current box (lx, "
         "ly).\n\n");
  const auto spheres = sphere_exprs(set);
  append(b, "region          plane plane 0.0 0.0 0.0 0.0 0.0 1.0 units box\n");
  for (const auto& e : spheres)
    append(b, "region          {} sphere ${} ${} {} {} side out units box\n", e.label, e.x, e.y,
           e.z, e.r);
  if (spheres.empty()) {
    append(b, "region          substrate plane 0.0 0.0 0.0 0.0 0.0 1.0 units box\n");
  } else {
    append(b, "region          substrate intersect {} plane", spheres.size() + 1);
    for (const auto& e : spheres) append(b, " {}", e.label);
    append(b, "\n");
  }
  append(b, "fix             substrate sheet wall/region substrate lj126 {} {} {}\n\n", lj.epsilon,
         lj.sigma, lj.cutoff);
  const double sr6 = std::pow(lj.sigma / lj.cutoff, 6);
  const double offset = 4 * lj.epsilon * sr6 * (sr6 - 1);
  append(b,
         "# per-atom wall energy, eV (offset E(rc) = {:.10g} eV as fix wall/region subtracts it)\n",
         offset);
  auto term = [&](const std::string& r) {
    return fmt::format("({0}<{1})*(4*{2}*(({3}/{0})^12-({3}/{0})^6)-({4:.17g}))", r, lj.cutoff,
                       lj.epsilon, lj.sigma, offset);
  };
  append(b, "variable        e_wall_plane atom \"{}\"\n", term("z"));
  std::string sum = "v_e_wall_plane";
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const auto& e = spheres[k];
    append(b, "variable        r_{0} atom \"sqrt((x-{1})^2+(y-{2})^2+(z-{3})^2)-{4}\"\n", e.label,
           e.x, e.y, e.z, e.r);
    append(b, "variable        e_wall_{} atom \"{}\"\n", e.label, term("v_r_" + e.label));
    sum += "+v_e_wall_" + e.label;
  }
  append(b, "variable        e_wall_atom atom \"{}\"\n", sum);
  append(b, "compute         e_wall sheet reduce sum v_e_wall_atom\n");
  append(b, "variable        e_substrate equal c_e_wall   # wall energy, eV\n");
  return fmt::to_string(b);
}

std::string format_setup_json(const scenario::Scenario& s, const AtomisticSetup& set) {
  using nlohmann::json;
  const auto& at = s.atomistic;
  const auto& p = at.protocol;
  json spheres = json::array();
  for (const Sphere& sp : set.spheres)
    spheres.push_back({{"particle", sp.particle},
                       {"image", sp.image},
                       {"center_A", {sp.center.x, sp.center.y, sp.center.z}},
                       {"radius_A", sp.radius},
                       {"shift", {sp.shift_x, sp.shift_y}}});
  json j = {
      {"format", "delam-atomistic-setup"},
      {"version", 1},
      {"delam_version", std::string(version())},
      {"scenario", scenario::identity_json(s)},
      {"model", fmt::format("atomistic-{}", to_string(set.model))},
      {"frame",
       {{"units", "A"},
        {"origin", "sheet centre"},
        {"sheet_centre_A", {0.0, 0.0}},
        {"x_axis", "graphene armchair direction"},
        {"substrate_plane_z_A", 0.0},
        {"substrate_plane", model_a(set) ? "LJ wall plane" : "top (001) Si atomic layer"},
        {"particle_rotation_deg", at.particle_rotation_deg}}},
      {"boundary", set.periodic ? "periodic" : "open"},
      {"lattice",
       {{"bond_length_A", set.lattice.d},
        {"cells", {set.lattice.nx, set.lattice.ny}},
        {"cell_A", {set.lattice.cell_x(), set.lattice.cell_y()}},
        {"size_A", {set.lattice.size_x(), set.lattice.size_y()}}}},
      {"box_A",
       {{"lo", {set.box_lo.x, set.box_lo.y, set.box_lo.z}},
        {"hi", {set.box_hi.x, set.box_hi.y, set.box_hi.z}}}},
      {"atoms",
       {{"total", set.x.size()},
        {"sheet", set.sheet_atoms},
        {"slab", set.slab_atoms},
        {"particles", set.particle_atoms}}},
      {"atom_types", {{"1", "C"}, {"2", "Si"}}},
      {"spheres", spheres},
      {"substrate_top_A", set.substrate_top},
      {"interaction_range_A", set.interaction_range},
      {"start_height_A", set.start_height},
      {"contact_criterion",
       {{"contact_distance_A", p.contact_distance},
        {"particle_clearance_radii", p.particle_clearance},
        {"contact_fraction", p.contact_fraction},
        {"away_atoms_at_start", set.away_atoms}}},
      {"stop_criterion",
       {{"motion_interval_steps", p.motion_interval},
        {"motion_tolerance_A", p.motion_tolerance},
        {"displacement_relative_to", "sheet centre of mass"}}},
      {"nuclei_ignored", !s.nuclei.empty()},
  };
  if (model_a(set)) {
    j["lj_wall"] = {
        {"epsilon_eV", at.lj.epsilon}, {"sigma_A", at.lj.sigma}, {"cutoff_A", at.lj.cutoff}};
  } else {
    j["silicon"] = {
        {"lattice_A", set.silicon.a},
        {"cell_A", {set.silicon.ax, set.silicon.ay}},
        {"strain", {set.silicon.strain_x, set.silicon.strain_y}},
        {"bottom_A", set.silicon.bottom},
        {"extent_A", {set.silicon.xlo, set.silicon.xhi, set.silicon.ylo, set.silicon.yhi}}};
  }
  return j.dump(2) + "\n";
}

}  // namespace delam::atomistic
