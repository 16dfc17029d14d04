#include "delam/coarse/lammps_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "delam/coarse/constants.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/format.hpp"
#include "delam/common/version.hpp"
#include "delam/io/lammps_dump.hpp"

namespace delam::coarse {
namespace {

std::string scenario_origin(const scenario::Scenario& s) {
  return fmt::format("scenario {} ({}, fnv1a64 {:016x})", s.name, s.source.string(), s.source_hash);
}

}  // namespace

io::LammpsData to_lammps_data(const System& sys, const std::string& title) {
  const Model& m = sys.model;
  io::LammpsData d;
  d.title = title;
  d.style = io::AtomStyle::molecular;
  d.atom_types = 1;
  d.bond_types = 1;
  d.improper_types = 1;
  d.masses = {m.mass};
  const auto& x = sys.state.x;
  d.box.lo = m.box.lo;
  d.box.hi = m.box.hi;
  if (!m.box.periodic_xy) {
    Vec3 lo = x.empty() ? Vec3{} : x[0], hi = lo;
    for (const Vec3& p : x) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const double pad = 5.0;
    d.box.lo = {std::min(lo.x - pad, m.box.lo.x), std::min(lo.y - pad, m.box.lo.y),
                std::min(0.0, lo.z - pad)};
    d.box.hi = {std::max(hi.x + pad, m.box.hi.x), std::max(hi.y + pad, m.box.hi.y),
                std::max(hi.z + pad, m.box.hi.z)};
  } else {
    double zlo = 0, zhi = m.box.hi.z;
    for (const Vec3& p : x) {
      zlo = std::min(zlo, p.z - 5);
      zhi = std::max(zhi, p.z + 5);
    }
    d.box.lo.z = zlo;
    d.box.hi.z = zhi;
  }
  d.atoms.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    io::DataAtom& a = d.atoms[i];
    a.id = sys.ids[i];
    a.molecule = 1;
    a.type = 1;
    a.x = x[i];
    a.x = m.box.wrap(x[i], a.image.data());
  }
  const bool moving = std::any_of(sys.state.v.begin(), sys.state.v.end(),
                                  [](const Vec3& v) { return v.x != 0 || v.y != 0 || v.z != 0; });
  if (moving)
    for (std::size_t i = 0; i < x.size(); ++i)
      d.velocities.emplace_back(sys.ids[i], sys.state.v[i]);
  for (const Bond& b : sys.topology.bonds) d.bonds.push_back({1, {sys.ids[b.i], sys.ids[b.j]}});
  for (const Quad& q : sys.topology.quads)
    d.impropers.push_back({1, {sys.ids[q.i], sys.ids[q.j], sys.ids[q.k], sys.ids[q.l]}});
  return d;
}

System system_from_data(const scenario::Scenario& s, const io::LammpsData& d,
                        const std::string& file) {
  if (d.style == io::AtomStyle::atomic)
    throw InputError(file, 0,
                     "atom style atomic has no bonds or impropers; the coarse model needs "
                     "atom_style molecular (or full) with Bonds and Impropers");
  if (d.bonds.empty())
    throw InputError(file, 0, "no Bonds: the coarse model needs the sheet's bonds");
  if (d.bond_types != 1 || d.improper_types > 1)
    throw InputError(file, 0,
                     fmt::format("{} bond types and {} improper types: the coarse model has "
                                 "one of each",
                                 d.bond_types, d.improper_types));
  const scenario::SheetLattice lat = scenario::coarse_lattice(s);
  const bool periodic = lat.periodic;
  if (periodic) {
    const double lx = d.box.hi.x - d.box.lo.x, ly = d.box.hi.y - d.box.lo.y;
    if (std::abs(lx - lat.size_x()) > 1e-6 || std::abs(ly - lat.size_y()) > 1e-6)
      throw InputError(file, 0,
                       fmt::format("box {:.6f} x {:.6f} A does not match the periodic sheet "
                                   "of the scenario ({:.6f} x {:.6f} A)",
                                   lx, ly, lat.size_x(), lat.size_y()));
  }

  System sys;
  const std::size_t n = d.atoms.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return d.atoms[a].id < d.atoms[b].id; });
  std::unordered_map<std::int64_t, int> index_of;
  index_of.reserve(n);
  sys.ids.resize(n);
  sys.state.resize(n);
  std::vector<Vec3> as_read(n);
  for (std::size_t k = 0; k < n; ++k) {
    const io::DataAtom& a = d.atoms[order[k]];
    sys.ids[k] = a.id;
    index_of[a.id] = static_cast<int>(k);
    as_read[k] = a.x;
    sys.state.x[k] = a.x;
    if (periodic) {
      sys.state.x[k].x += a.image[0] * lat.size_x();
      sys.state.x[k].y += a.image[1] * lat.size_y();
    }
  }
  for (const auto& [id, v] : d.velocities)
    sys.state.v[static_cast<std::size_t>(index_of.at(id))] = v;
  sys.topology.particles = static_cast<int>(n);
  for (const auto& b : d.bonds)
    sys.topology.bonds.push_back({index_of.at(b.atoms[0]), index_of.at(b.atoms[1])});
  for (const auto& q : d.impropers)
    sys.topology.quads.push_back({index_of.at(q.atoms[0]), index_of.at(q.atoms[1]),
                                  index_of.at(q.atoms[2]), index_of.at(q.atoms[3])});
  sys.model = build_model(s, lat, as_read);
  if (periodic) {
    sys.model.box.lo.x = d.box.lo.x;
    sys.model.box.hi.x = d.box.hi.x;
    sys.model.box.lo.y = d.box.lo.y;
    sys.model.box.hi.y = d.box.hi.y;
  }
  // Spring anchors are unwrapped positions (fix spring/self); open sheets have no wrapping.
  for (std::size_t m = 0; m < sys.model.edge.members.size(); ++m)
    sys.model.edge.anchors[m] = sys.state.x[static_cast<std::size_t>(sys.model.edge.members[m])];
  return sys;
}

std::string format_model_lmp(const scenario::Scenario& s, const System& sys) {
  const Model& m = sys.model;
  const auto& c = s.coarse;
  const bool periodic = m.box.periodic_xy;
  fmt::memory_buffer b;
  append(b,
         "# delam coarse-grained sheet model (Budrikis et al., Appendix A), LAMMPS metal units\n");
  append(
      b,
      "# {}\n# written by delam {}; included by in.coarse.lmp, reads the data file ${{data}}\n\n",
      scenario_origin(s), version());
  append(b, "units           metal\natom_style      molecular\n");
  append(b, "boundary        {}\n", periodic ? "p p m" : "m m m");
  append(b, "atom_modify     map array\n");
  append(b, "# no pair style: ghosts for bonds/impropers (span <= 2a) need an explicit cutoff\n");
  append(b, "comm_modify     cutoff {}\n", std::max(14.0, 3 * m.bond.r0));
  append(b, "read_data       ${{data}}\n");
  append(b, "mass            * {}   # g/mol (the paper gives none; README \"Particle mass\")\n\n",
         m.mass);
  append(b, "pair_style      none   # 'zero' would allocate ~0.5 GB of bins for 12 k atoms\n");
  append(b, "bond_style      harmonic\n");
  append(b, "bond_coeff      1 {} {}   # E = K (r - r0)^2, K = n k_s* (eV/A^2), r0 = a (A)\n",
         m.bond.k, m.bond.r0);
  append(b, "improper_style  harmonic\n");
  append(b, "improper_coeff  1 {} 180.0   # E = K (chi - chi0)^2, K = n^3 k_b* (eV/rad^2)\n",
         m.improper.k);
  append(b, "timestep        {}   # ps\n\n", m.timestep);

  append(b, "# ---- groups (defined from the positions just read) ----\n");
  if (!periodic && !m.edge.members.empty()) {
    append(b, "# edge friction band: particles outside a rectangle {} nm in from every edge\n",
           c.edge_band_nm);
    append(b, "region          interior block {} {} {} {} INF INF units box\n", m.inner_xlo,
           m.inner_xhi, m.inner_ylo, m.inner_yhi);
    append(
        b,
        "group           interior region interior\ngroup           edge subtract all interior\n");
  }
  for (std::size_t k = 0; k < s.nuclei.size(); ++k) {
    const auto& nu = s.nuclei[k];
    const scenario::NucleusFrame fr = nu.frame_A();
    const double x0 = fr.x0, y0 = fr.y0, len = fr.length, ux = fr.ux, uy = fr.uy;
    const std::size_t id = k + 1;
    append(b, "# nucleus {}: centre line ({}, {}) -> ({}, {}) nm, {} nm wide\n", id, nu.from_nm.x,
           nu.from_nm.y, nu.to_nm.x, nu.to_nm.y, nu.width_nm);
    append(b, "variable        nucleus{}_along atom \"(x-({}))*({})+(y-({}))*({})\"\n", id, x0, ux,
           y0, uy);
    append(b, "variable        nucleus{}_across atom \"-(x-({}))*({})+(y-({}))*({})\"\n", id, x0,
           uy, y0, ux);
    append(
        b,
        "variable        nucleus{0}_in atom \"v_nucleus{0}_along>=0 && v_nucleus{0}_along<={1} && "
        "abs(v_nucleus{0}_across)<={2}\"\n",
        id, len, fr.half_width);
    append(b, "group           nucleus{0} variable nucleus{0}_in\n", id);
  }

  append(b,
         "\n# ---- integration and the model's fixes (this order is delam's force order) ----\n");
  append(b, "fix             integrate all nve\n");
  if (m.adhesion.kind == scenario::AdhesionKind::lj) {
    const LjWall126& lj = m.adhesion.lj;
    append(b,
           "# adhesion = \"lj\": E = 4 eps [(sigma/z)^12 - (sigma/z)^6] - E(r_c) per particle, "
           "eps = {} eV\n# (model A's wall x {:.10g} carbon atoms per particle)\n",
           lj.epsilon, derive_constants(s).carbons_per_particle);
    append(b, "fix             adhesion all wall/lj126 zlo 0.0 {} {} {} units box\n", lj.epsilon,
           lj.sigma, lj.cutoff);
  } else {
    append(b, "fix             adhesion all addforce 0.0 0.0 {}   # eV/A, on every particle\n",
           m.adhesion.constant.force_z);
  }
  append(b, "region          substrate plane 0 0 0 0 0 1 units box\n");
  append(
      b,
      "# E = eps (r_c - z)^2 for z < r_c; its f_ID energy is stale in this LAMMPS: use v_e_wall\n");
  append(b, "fix             substrate all wall/region substrate harmonic {} 1.0 {}\n",
         m.wall.epsilon, m.wall.cutoff);
  for (std::size_t k = 0; k < m.indenters.size(); ++k) {
    const auto& ind = m.indenters[k];
    append(b,
           "fix             particle{} all indent {} sphere {} {} {} {} side out units box"
           "   # E = K/3 (R - r)^3\n",
           k + 1, ind.k, ind.center.x, ind.center.y, ind.center.z, ind.radius);
  }
  if (!periodic && !m.edge.members.empty())
    append(b, "fix             friction edge spring/self {} xy   # eV/A^2, in-plane only\n",
           m.edge.k);
  for (std::size_t k = 0; k < s.nuclei.size(); ++k)
    append(b, "fix             pull{0} nucleus{0} addforce 0.0 0.0 {1}   # eV/A, upward\n", k + 1,
           m.nuclei[k].force.z);
  append(b, "fix             damping all viscous {}   # gamma, eV ps/A^2\n\n", m.damping);

  append(b, "# ---- energies of every term (eV) and per-particle outputs ----\n");
  append(b, "variable        e_wall_atom atom \"(z<{0})*{1}*({0}-z)^2\"\n", m.wall.cutoff,
         m.wall.epsilon);
  append(b, "compute         e_wall all reduce sum v_e_wall_atom\n");
  std::string indent_sum = "0";
  for (std::size_t k = 0; k < m.indenters.size(); ++k)
    indent_sum += fmt::format("+f_particle{}", k + 1);
  append(b, "variable        e_bond equal ebond\nvariable        e_improper equal eimp\n");
  append(b, "variable        e_wall equal c_e_wall\n");
  append(b, "variable        e_indent equal {}\n", indent_sum);
  append(b, "variable        e_adhesion equal f_adhesion\n");
  append(b, "variable        e_edge equal {}\n",
         (!periodic && !m.edge.members.empty()) ? "f_friction" : "0");
  std::string nuclei_sum = "0";
  for (std::size_t k = 0; k < s.nuclei.size(); ++k) nuclei_sum += fmt::format("+f_pull{}", k + 1);
  append(b, "variable        e_nuclei equal {}\n", nuclei_sum);
  append(b, "compute         pe_atom all pe/atom bond improper\n");
  append(
      b,
      "compute         stress all stress/atom NULL ke bond improper   # bar*A^3 (paper Eq. A1)\n");
  return fmt::to_string(b);
}

namespace {

/// The lj approach stage (coarse.approach_force = f > 0, x c^2 already): `fix addforce` of -f
/// eV/A on every particle on top of the model, chunks to the paper's criterion (or maxsteps),
/// then unfixed and the snapshot retaken, so that the protocol below runs the pure lj model from
/// the approached state: step for step what `delam coarse run` does (run.cpp, approach_phase).
void write_approach_stage(fmt::memory_buffer& b, double f) {
  append(b, "# ---- the lj approach stage (coarse.approach_force; docs/model.md) ----\n");
  append(b, "fix             approach all addforce 0.0 0.0 {}   # eV/A, on every particle\n", -f);
  append(b, "label           approach\n");
  append(b,
         "  variable      left equal "
         "\"v_chunk*(v_chunk<=v_maxsteps-step)+(v_maxsteps-step)*(v_chunk>v_maxsteps-step)\"\n");
  append(b, "  run           ${{left}}\n");
  append(b, "  variable      moved_max equal c_max_moved\n");
  append(b, "  print         \"delam-approach step $(step) max_displacement ${{moved_max}} A\"\n");
  append(b,
         "  if            \"${{left}} == ${{chunk}} && ${{moved_max}} < ${{tol}}\" then \"jump "
         "SELF approached\"\n");
  append(b, "  if            \"$(step) >= ${{maxsteps}}\" then \"jump SELF approached\"\n");
  append(b, "  unfix         snapshot\n");
  append(b, "  fix           snapshot all store/state 0 xu yu zu\n");
  append(b, "  jump          SELF approach\n");
  append(b, "label           approached\n");
  append(b, "print           \"delam-approach done at step $(step): pure lj from here\"\n");
  append(b, "unfix           approach\n");
  append(b, "unfix           snapshot\n");
  append(b, "fix             snapshot all store/state 0 xu yu zu\n\n");
}

}  // namespace

void write_lammps_deck(const scenario::Scenario& s, const System& sys,
                       const std::filesystem::path& dir, const std::string& dir_name) {
  const auto& c = s.coarse;
  const std::string run_cmd = fmt::format("cd {} && lmp -in {}   (or: mpirun -np N lmp -in {})",
                                          dir_name, DeckFiles::input, DeckFiles::input);
  io::LammpsData data = to_lammps_data(sys, fmt::format("delam {} coarse sheet, {}; run: {}",
                                                        version(), scenario_origin(s), run_cmd));
  write_file_atomically(dir / DeckFiles::data, io::format_lammps_data(data));
  write_file_atomically(dir / DeckFiles::model, format_model_lmp(s, sys));

  fmt::memory_buffer b;
  append(b, "# delam coarse-grained model: the paper's damped protocol (Appendix A)\n");
  append(b, "# {}\n# written by delam {}\n", scenario_origin(s), version());
  append(b, "# run:  {}\n", run_cmd);
  append(
      b,
      "# Stops when the largest displacement between snapshots ${{chunk}} steps apart is below\n");
  append(b,
         "# ${{tol}} A (the paper's criterion), or after ${{maxsteps}} steps. Override with -var "
         "NAME VALUE.\n\n");
  append(b, "variable        data index {}\n", DeckFiles::data);
  append(b, "variable        chunk index {}   # steps between snapshots\n", c.snapshot_interval);
  append(b, "variable        tol index {}   # A\n", c.displacement_tolerance);
  append(b, "variable        maxsteps index {}\n", c.max_steps);
  append(b, "variable        thermo_every index 1000\n\n");
  append(b, "include         {}\n\n", DeckFiles::model);
  append(b, "# displacement since the last snapshot (unwrapped coordinates)\n");
  append(b, "compute         unwrapped all property/atom xu yu zu\n");
  append(b, "fix             snapshot all store/state 0 xu yu zu\n");
  append(b,
         "variable        moved atom "
         "\"sqrt((c_unwrapped[1]-f_snapshot[1])^2+(c_unwrapped[2]-f_snapshot[2])^2+(c_unwrapped[3]-"
         "f_snapshot[3])^2)\"\n");
  append(b, "compute         max_moved all reduce max v_moved\n");
  append(b, "thermo          ${{thermo_every}}\n");
  std::string energy_columns;
  for (const TermInfo& t : kTerms) energy_columns += fmt::format(" v_{}", t.lammps_variable);
  append(b, "thermo_style    custom step pe{} fmax c_max_moved\n", energy_columns);
  append(b, "thermo_modify   norm no format float %.10g\n");
  append(b,
         "dump            trajectory all custom ${{chunk}} traj.dump id x y z xu yu zu fx fy fz "
         "c_pe_atom c_stress[*]\n");
  append(b, "dump_modify     trajectory sort id format float %.17g\n\n");
  if (c.approach_force > 0) write_approach_stage(b, c.approach_force);
  append(b, "label           protocol\n");
  append(b,
         "  variable      left equal "
         "\"v_chunk*(v_chunk<=v_maxsteps-step)+(v_maxsteps-step)*(v_chunk>v_maxsteps-step)\"\n");
  append(b, "  run           ${{left}}\n");
  append(b, "  variable      moved_max equal c_max_moved\n");
  append(b, "  print         \"delam-criterion step $(step) max_displacement ${{moved_max}} A\"\n");
  append(b,
         "  if            \"${{left}} == ${{chunk}} && ${{moved_max}} < ${{tol}}\" then \"jump "
         "SELF converged\"\n");
  append(b, "  if            \"$(step) >= ${{maxsteps}}\" then \"jump SELF stopped\"\n");
  append(b, "  unfix         snapshot\n");
  append(b, "  fix           snapshot all store/state 0 xu yu zu\n");
  append(b, "  jump          SELF protocol\n");
  append(b, "label           converged\n");
  append(b, "print           \"delam-criterion met at step $(step)\"\n");
  append(b, "jump            SELF finish\n");
  append(b, "label           stopped\n");
  append(b, "print           \"delam-criterion NOT met by step $(step)\"\n");
  append(b, "label           finish\n");
  append(b, "# the final state with forces, per-particle energy and stress\n");
  append(b, "undump          trajectory\n");
  append(b,
         "dump            final all custom 1 final.dump id x y z xu yu zu fx fy fz c_pe_atom "
         "c_stress[*]\n");
  append(b, "dump_modify     final sort id format float %.17g\n");
  append(b, "run             0\n");
  append(b, "write_data      final.data\n");
  write_file_atomically(dir / DeckFiles::input, fmt::to_string(b));
}

void write_continuation(const scenario::Scenario& s, const System& start, const System& fin,
                        const std::filesystem::path& dir, const std::string& dir_name) {
  write_file_atomically(dir / ContinueFiles::start_data,
                        io::format_lammps_data(to_lammps_data(
                            start, fmt::format("delam {} coarse START state (groups and spring "
                                               "anchors of continue.lmp), {}",
                                               version(), scenario_origin(s)))));
  write_file_atomically(dir / ContinueFiles::model, format_model_lmp(s, start));
  const Model& m = fin.model;
  io::DumpFrame f;
  f.timestep = fin.step;
  const io::LammpsData box = to_lammps_data(fin, "");  // the box final.data uses
  f.box.lo = box.box.lo;
  f.box.hi = box.box.hi;
  f.box.flags = m.box.periodic_xy ? std::array<std::string, 3>{"pp", "pp", "mm"}
                                  : std::array<std::string, 3>{"mm", "mm", "mm"};
  f.columns = {"x", "y", "z", "ix", "iy", "iz", "vx", "vy", "vz"};
  for (std::size_t i = 0; i < fin.state.x.size(); ++i) {
    int image[3] = {0, 0, 0};
    const Vec3 x = m.box.wrap(fin.state.x[i], image);
    const Vec3& v = fin.state.v[i];
    f.ids.push_back(fin.ids[i]);
    for (double c :
         {x.x, x.y, x.z, double(image[0]), double(image[1]), double(image[2]), v.x, v.y, v.z})
      f.values.push_back(c);
  }
  std::string dump;
  io::append_dump_frame(dump, f);
  write_file_atomically(dir / ContinueFiles::state, dump);

  fmt::memory_buffer b;
  append(b, "# delam: continue this coarse run in LAMMPS with exactly its system\n");
  append(b, "# {}\n# written by delam {}\n", scenario_origin(s), version());
  append(b, "# run:  cd {} && lmp -in {} [-var steps N]\n", dir_name, ContinueFiles::input);
  append(b,
         "# The groups (edge band, nuclei) and the fix spring/self anchors are defined from the\n"
         "# run's START state ({}), as in the run; the final state (step {}: positions, image\n"
         "# flags, velocities) is then read over it from {}. (read_data final.data alone would\n"
         "# define them from the final positions: another edge group, zero spring energy.)\n\n",
         ContinueFiles::start_data, fin.step, ContinueFiles::state);
  append(b, "variable        data index {}\n", ContinueFiles::start_data);
  append(b, "variable        steps index 0\n");
  append(b, "include         {}\n", ContinueFiles::model);
  append(b, "read_dump       {} {} x y z ix iy iz vx vy vz box yes\n", ContinueFiles::state,
         fin.step);
  append(b, "# max |F| of the potential terms: fix viscous subtracts gamma v from f\n");
  append(b,
         "variable        f_potential atom \"sqrt((fx+{0}*vx)^2+(fy+{0}*vy)^2+(fz+{0}*vz)^2)\"\n",
         m.damping);
  append(b, "compute         max_force all reduce max v_f_potential\n");
  append(b,
         "thermo_style    custom step pe ke v_e_bond v_e_improper v_e_wall v_e_indent "
         "v_e_adhesion v_e_edge v_e_nuclei c_max_force\n");
  append(b, "thermo_modify   norm no format float %.10g\nthermo          1000\n");
  append(b, "run             0\n");
  append(b,
         "print           \"delam-continue step $(step) bond $(v_e_bond:%.17g) improper "
         "$(v_e_improper:%.17g) wall $(v_e_wall:%.17g) indent $(v_e_indent:%.17g) adhesion "
         "$(v_e_adhesion:%.17g) edge $(v_e_edge:%.17g) nuclei $(v_e_nuclei:%.17g) potential "
         "$(v_e_bond+v_e_improper+v_e_wall+v_e_indent+v_e_adhesion+v_e_edge+v_e_nuclei:%.17g) "
         "kinetic $(ke:%.17g) max_force $(c_max_force:%.17g)\"\n");
  append(b, "if              \"${{steps}} > 0\" then \"run ${{steps}}\"\n");
  write_file_atomically(dir / ContinueFiles::input, fmt::to_string(b));
}

}  // namespace delam::coarse
