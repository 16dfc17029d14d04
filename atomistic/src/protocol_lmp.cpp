// The LAMMPS protocol deck of an atomistic setup (in.atomistic.lmp): stages (i)-(iv) of the
// paper's Appendix C and the final outputs, each stage one function.
#include <fmt/format.h>

#include "deck_parts.hpp"
#include "delam/atomistic/deck.hpp"
#include "delam/common/format.hpp"

namespace delam::atomistic {

using detail::frame_comment;
using detail::header;
using detail::model_a;
using detail::sphere_exprs;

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

}  // namespace delam::atomistic
