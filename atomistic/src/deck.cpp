#include "delam/atomistic/deck.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/format.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/version.hpp"
#include "delam/scenario/identity.hpp"

namespace delam::atomistic {
namespace fs = std::filesystem;
using scenario::AtomisticModel;

namespace {

bool model_a(const AtomisticSetup& set) { return set.model == AtomisticModel::lj_wall; }

/// LAMMPS expression for a sphere centre coordinate: images follow the (possibly relaxed) box.
std::string centre_expr(double primary, int shift, const char* length) {
  if (shift == 0) return fmt::format("({})", primary);
  return fmt::format("({}+({})*{})", primary, shift, length);
}

struct SphereExpr {
  std::string x, y;
  double z, r;
  std::string label;
};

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

}  // namespace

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

namespace {

/// The deck's opening comment: how to run it, the frame, the sheet, what each stage does and
/// the outputs (comment lines only).
void protocol_comment(fmt::memory_buffer& b, const scenario::Scenario& s, const AtomisticSetup& set,
                      const std::string& dir_name) {
  const bool a = model_a(set);
  const auto& p = s.atomistic.protocol;
  header(b, s,
         fmt::format("delam atomistic protocol, model {} (Budrikis et al., Appendix C)",
                     to_string(set.model)));
  append(b, "# run:  {}\n", run_command(dir_name));
  append(b,
         "#       or: delam atomistic run {} --np N. Read it with -in: the stages loop with 'jump "
         "SELF',\n",
         dir_name);
  append(b, "#       which does not work when the input comes from stdin.\n");
  frame_comment(b, s, set);
  append(b, "# Sheet: {}; {} atoms in all.\n", describe_lattice(s, set.lattice), set.x.size());
  append(b, "#\n# Stages (each announced by a 'delam-stage N' line in the log):\n");
  append(b, "#  (i)   CG minimisation of the sheet alone{}.\n",
         set.periodic && a ? ", the in-plane box relaxed to zero stress (fix box/relax)" : "");
  append(b,
         "#  (ii)  its lowest atom placed at z = start_height = {:.4f} A (the substrate top {:.4f} "
         "A + the\n",
         set.start_height, set.substrate_top);
  append(b,
         "#        interaction range {} A + start_gap {} A); Gaussian velocities at T, plus "
         "-approach_velocity in z.\n",
         set.interaction_range, p.start_gap);
  append(b,
         "#  (iii) NVE + Berendsen at T (tau; on the motion relative to the sheet's centre of "
         "mass, so the\n");
  append(b,
         "#        approach is neither damped nor amplified) until contacted >= contact_fraction, "
         "checked every\n");
  append(b,
         "#        check_interval steps, at most contact_max_steps. contacted = fraction of the "
         "sheet atoms\n");
  append(b,
         "#        farther (in-plane) than particle_clearance x R from every particle centre that "
         "are below\n");
  append(b,
         "#        z = contact_distance. Approach drive (not in the paper; press_force = 0 "
         "switches it off):\n");
  append(b,
         "#        press_force eV/A pushes every atom above contact_distance toward the substrate "
         "while the\n");
  append(b,
         "#        sheet's centre of mass approaches slower than approach_velocity; measured here, "
         "without it a\n");
  append(b,
         "#        periodic 10 nm sheet dropped onto 2 nm spheres bounced off the short-ranged "
         "wall and floated.\n");
  append(b,
         "#  (iv)  no thermostat, no drive; fix viscous damping until the largest atom "
         "displacement over\n");
  append(b,
         "#        motion_interval steps (relative to the sheet's centre of mass, which may slide "
         "on a\n");
  append(b,
         "#        frictionless wall; its speed is reported as 'drift') is below motion_tolerance "
         "A, at most\n");
  append(b, "#        relax_max_steps.\n");
  append(b,
         "# Outputs: {} every dump_interval steps, {} (sheet atoms sorted by id: id type x y z\n",
         RunFiles::trajectory, RunFiles::final_dump);
  append(
      b,
      "#   c_stress[1..6] (bar*A^3: xx yy zz xy xz yz) c_pe_atom), {} (every atom), log.lammps.\n",
      RunFiles::final_data);
  append(b, "# Every parameter below is an index variable: override with -var NAME VALUE.\n\n");
}

/// The protocol parameters as index variables (overridable with -var NAME VALUE; lengths A,
/// times ps, forces eV/A), then the include of the system file.
void protocol_variables(fmt::memory_buffer& b, const scenario::AtomisticProtocol& p,
                        const AtomisticSetup& set) {
  append(b, "variable        data index {}\n", RunFiles::start_data);
  append(b, "variable        final_dump index {}\nvariable        final_data index {}\n",
         RunFiles::final_dump, RunFiles::final_data);
  append(b,
         "variable        last_stage index 4   # stop after this stage (1-4); the outputs are "
         "written anyway\n");
  append(b, "variable        minimize_etol index {}   # relative energy change\n",
         p.minimize_energy_tolerance);
  append(b, "variable        minimize_ftol index {}   # eV/A, norm of the global force vector\n",
         p.minimize_force_tolerance);
  append(b, "variable        minimize_maxiter index {}\n", p.minimize_max_iterations);
  append(b, "variable        start_height index {:.10g}   # A\n", set.start_height);
  append(b, "variable        approach_velocity index {}   # A/ps\n", p.approach_velocity);
  append(b, "variable        temperature index {}   # K\n", p.temperature);
  append(b, "variable        thermostat_tau index {}   # ps\n", p.thermostat_tau);
  append(b, "variable        seed index {}\n", p.seed);
  append(b, "variable        press_force index {}   # eV/A\n", p.press_force);
  append(b, "variable        contact_distance index {}   # A above z = 0\n", p.contact_distance);
  append(b, "variable        contact_fraction index {}\n", p.contact_fraction);
  append(b, "variable        check_interval index {}   # steps\n", p.check_interval);
  append(b, "variable        contact_max_steps index {}\n", p.contact_max_steps);
  append(b, "variable        damping index {}   # eV ps/A^2 (fix viscous gamma)\n", p.damping);
  append(b, "variable        motion_interval index {}   # steps\n", p.motion_interval);
  append(b, "variable        motion_tolerance index {}   # A\n", p.motion_tolerance);
  append(b, "variable        relax_max_steps index {}\n", p.relax_max_steps);
  append(b, "variable        dump_interval index {}   # steps\n\n", p.dump_interval);
  append(b, "include         {}\n\n", RunFiles::system);
}

/// The contact criterion: v_contacted = fraction of the sheet atoms farther (in-plane) than
/// particle_clearance x R from every sphere centre (images follow the box) that are below
/// z = contact_distance; the thermal temperature compute; thermo_modify.
void contact_criterion(fmt::memory_buffer& b, const scenario::AtomisticProtocol& p,
                       const AtomisticSetup& set) {
  append(
      b,
      "# ---- contact criterion (in-plane clearance {} x R; sphere images follow the box) ----\n",
      p.particle_clearance);
  std::string away;
  for (const auto& e : sphere_exprs(set)) {
    const double c = p.particle_clearance * e.r;
    away += fmt::format("{}((x-{})^2+(y-{})^2>{:.10g})", away.empty() ? "" : "*", e.x, e.y, c * c);
  }
  append(b, "variable        away atom \"{}\"\n", away.empty() ? "1" : away);
  append(b, "variable        in_contact atom \"v_away*(z<v_contact_distance)\"\n");
  append(b,
         "compute         n_away sheet reduce sum v_away\ncompute         n_contact sheet reduce "
         "sum v_in_contact\n");
  append(b, "variable        contacted equal c_n_contact/(c_n_away+(c_n_away==0))\n");
  append(b,
         "compute         temp_thermal sheet temp/com   # temperature without the centre-of-mass "
         "motion\n");
  append(b, "thermo_modify   norm no flush yes lost error\n\n");
}

/// Stage (i): CG minimisation of the sheet alone (model B: the substrate frozen; periodic
/// model A: the in-plane box relaxed to zero stress), then the minimised state printed.
void stage_minimize(fmt::memory_buffer& b, const AtomisticSetup& set) {
  const bool a = model_a(set);
  append(b, "# ---- (i) CG minimisation of the sheet alone ----\n");
  append(b, "print           \"delam-stage 1 minimize\"\n");
  append(b, "thermo_style    custom step pe c_e_sheet fnorm lx ly\nthermo          100\n");
  if (!a) append(b, "fix             freeze substrate setforce 0.0 0.0 0.0\n");
  if (set.periodic && a)
    append(b, "fix             relax_box all box/relax x 0.0 y 0.0 couple none vmax 0.001\n");
  append(b, "min_style       cg\n");
  append(b,
         "minimize        ${{minimize_etol}} ${{minimize_ftol}} ${{minimize_maxiter}} "
         "$(10*v_minimize_maxiter)\n");
  if (set.periodic && a) append(b, "unfix           relax_box\n");
  if (!a) append(b, "unfix           freeze\n");
  append(b,
         "print           \"delam-minimized step $(step) sheet_energy_per_atom "
         "$(c_e_sheet/count(sheet):%.10f) "
         "lx $(lx:%.10f) ly $(ly:%.10f) fnorm $(fnorm:%.3e)\"\n");
  append(b, "reset_timestep  0\n");
  append(b, "if              \"${{last_stage}} < 2\" then \"jump SELF finish\"\n\n");
}

/// Stage (ii): the sheet's lowest atom moved to z = start_height, the substrate included,
/// Gaussian velocities at T plus -approach_velocity in z, the trajectory dump started.
void stage_place(fmt::memory_buffer& b, const AtomisticSetup& set) {
  append(b,
         "# ---- (ii) place the sheet just beyond the interaction range, thermal + approach "
         "velocity ----\n");
  append(b, "print           \"delam-stage 2 place\"\n");
  append(b, "variable        lift equal v_start_height-bound(sheet,zmin)\n");
  append(b, "displace_atoms  sheet move 0.0 0.0 ${{lift}} units box\n");
  append(b, "include         {}\n", RunFiles::substrate);
  append(b,
         "velocity        sheet create ${{temperature}} ${{seed}} dist gaussian mom yes rot {} "
         "loop geom\n",
         set.periodic ? "no" : "yes");
  append(b, "velocity        sheet set NULL NULL $(-v_approach_velocity) sum yes units box\n");
  append(b,
         "thermo_style    custom step temp c_temp_thermal pe ke v_e_substrate c_zmin c_zmax "
         "v_contacted\n");
  append(b, "thermo          ${{check_interval}}\n");
  append(b,
         "dump            trajectory sheet custom ${{dump_interval}} {} id type x y z c_stress[*] "
         "c_pe_atom\n",
         RunFiles::trajectory);
  append(b, "dump_modify     trajectory sort id format float %.10g\n");
  append(b, "if              \"${{last_stage}} < 3\" then \"jump SELF finish\"\n\n");
}

/// Stage (iii): NVE + Berendsen (on the motion relative to the sheet's centre of mass) and the
/// approach drive, in check_interval chunks until contacted >= contact_fraction or
/// contact_max_steps.
void stage_contact(fmt::memory_buffer& b) {
  append(
      b,
      "# ---- (iii) NVE + Berendsen until the sheet is in contact away from the particles ----\n");
  append(b, "print           \"delam-stage 3 contact\"\n");
  append(b, "fix             integrate sheet nve\n");
  append(b,
         "fix             thermostat sheet temp/berendsen ${{temperature}} ${{temperature}} "
         "${{thermostat_tau}}\n");
  append(b, "fix_modify      thermostat temp temp_thermal\n");
  append(b,
         "variable        drive atom "
         "\"-v_press_force*(z>v_contact_distance)*(vcm(sheet,z)>-v_approach_velocity)\"\n");
  append(b, "fix             approach_drive sheet addforce 0.0 0.0 v_drive\n");
  append(b, "variable        contact_end equal $(step+v_contact_max_steps)\n");
  append(b, "label           contact_loop\n");
  append(b, "  run           ${{check_interval}} post no\n");
  append(b,
         "  print         \"delam-check contact step $(step) contacted $(v_contacted:%.6f) zmin "
         "$(c_zmin:%.4f)\"\n");
  append(b,
         "  if            \"$(v_contacted) >= ${{contact_fraction}}\" then \"jump SELF "
         "contact_reached\"\n");
  append(b, "  if            \"$(step) >= ${{contact_end}}\" then \"jump SELF contact_timeout\"\n");
  append(b, "  jump          SELF contact_loop\n");
  append(b, "label           contact_timeout\n");
  append(
      b,
      "print           \"delam-contact not-reached step $(step) contacted $(v_contacted:%.6f)\"\n");
  append(b, "jump            SELF contact_done\n");
  append(b, "label           contact_reached\n");
  append(b,
         "print           \"delam-contact reached step $(step) contacted $(v_contacted:%.6f)\"\n");
  append(b, "label           contact_done\n");
  append(b, "unfix           approach_drive\nunfix           thermostat\n");
  append(b, "if              \"${{last_stage}} < 4\" then \"jump SELF finish\"\n\n");
}

/// Stage (iv): fix viscous damping in motion_interval chunks until the largest atom
/// displacement per chunk (relative to the sheet's centre of mass) is below motion_tolerance,
/// or relax_max_steps.
void stage_relax(fmt::memory_buffer& b) {
  append(b, "# ---- (iv) damped relaxation until atom motion stops ----\n");
  append(b, "print           \"delam-stage 4 relax\"\n");
  append(b, "fix             damping sheet viscous ${{damping}}\n");
  append(b, "compute         unwrapped sheet property/atom xu yu zu\n");
  append(b,
         "# displacement since the last snapshot, relative to the sheet's centre of mass: on a "
         "frictionless\n");
  append(b,
         "# substrate the sheet as a whole may keep sliding (a zero mode) after its shape has "
         "settled\n");
  append(b, "fix             snapshot sheet store/state 0 xu yu zu\n");
  append(
      b,
      "variable        cm0x equal $(xcm(sheet,x))\nvariable        cm0y equal $(xcm(sheet,y))\n");
  append(b, "variable        cm0z equal $(xcm(sheet,z))\n");
  append(b,
         "variable        moved atom \"sqrt((c_unwrapped[1]-f_snapshot[1]-xcm(sheet,x)+v_cm0x)^2+"
         "(c_unwrapped[2]-f_snapshot[2]-xcm(sheet,y)+v_cm0y)^2+(c_unwrapped[3]-f_snapshot[3]-xcm("
         "sheet,z)+v_cm0z)^2)\"\n");
  append(b,
         "variable        drift equal sqrt(vcm(sheet,x)^2+vcm(sheet,y)^2)   # in-plane sliding "
         "speed, A/ps\n");
  append(b, "compute         max_moved sheet reduce max v_moved\n");
  append(b,
         "thermo_style    custom step temp pe ke v_e_substrate c_zmin c_zmax v_contacted "
         "c_max_moved\n");
  append(b, "variable        relax_end equal $(step+v_relax_max_steps)\n");
  append(b, "label           relax_loop\n");
  append(b, "  run           ${{motion_interval}} post no\n");
  append(b,
         "  print         \"delam-check relax step $(step) max_displacement $(c_max_moved:%.6g) "
         "contacted $(v_contacted:%.6f)\"\n");
  append(b,
         "  if            \"$(c_max_moved) < ${{motion_tolerance}}\" then \"jump SELF relaxed\"\n");
  append(b, "  if            \"$(step) >= ${{relax_end}}\" then \"jump SELF relax_timeout\"\n");
  append(b, "  unfix         snapshot\n");
  append(b, "  fix           snapshot sheet store/state 0 xu yu zu\n");
  append(
      b,
      "  variable      cm0x equal $(xcm(sheet,x))\n  variable      cm0y equal $(xcm(sheet,y))\n");
  append(b, "  variable      cm0z equal $(xcm(sheet,z))\n");
  append(b, "  jump          SELF relax_loop\n");
  append(b, "label           relax_timeout\n");
  append(b,
         "print           \"delam-relax not-met step $(step) max_displacement $(c_max_moved:%.6g) "
         "drift $(v_drift:%.3g)\"\n");
  append(b, "jump            SELF finish\n");
  append(b, "label           relaxed\n");
  append(b,
         "print           \"delam-relax met step $(step) max_displacement $(c_max_moved:%.6g) "
         "drift $(v_drift:%.3g)\"\n\n");
}

/// The outputs after any stage: the final dump (sheet atoms sorted by id), the delam-final
/// report line, the data file of every atom and the delam-complete marker.
void final_outputs(fmt::memory_buffer& b) {
  append(b,
         "# ---- outputs: the final state (sheet atoms sorted by id) and every atom as a data file "
         "----\n");
  append(b, "label           finish\n");
  append(b, "if              \"${{last_stage}} >= 2\" then \"undump trajectory\"\n");
  append(
      b,
      "dump            final sheet custom 1 ${{final_dump}} id type x y z c_stress[*] c_pe_atom\n");
  append(b, "dump_modify     final sort id format float %.10g\n");
  append(b, "run             0 post no\nundump          final\n");
  append(b, "# (report before write_data: its system init makes the computes stale)\n");
  append(b, "if              \"${{last_stage}} >= 2\" then \"jump SELF final_report\"\n");
  append(b, "print           \"delam-final step $(step) pe $(pe:%.10g)\"\n");
  append(b, "jump            SELF write_final_data\n");
  append(b, "label           final_report\n");
  append(b,
         "print           \"delam-final step $(step) contacted $(v_contacted:%.6f) away_atoms "
         "$(c_n_away) "
         "e_substrate $(v_e_substrate:%.10g) pe $(pe:%.10g)\"\n");
  append(b, "label           write_final_data\n");
  append(b, "write_data      ${{final_data}}\n");
  append(b, "print           \"delam-complete\"\n");
}

}  // namespace

std::string format_protocol_lmp(const scenario::Scenario& s, const AtomisticSetup& set,
                                const std::string& dir_name) {
  const auto& p = s.atomistic.protocol;
  fmt::memory_buffer b;
  protocol_comment(b, s, set, dir_name);
  protocol_variables(b, p, set);
  contact_criterion(b, p, set);
  stage_minimize(b, set);
  stage_place(b, set);
  stage_contact(b);
  stage_relax(b);
  final_outputs(b);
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
