#include "delam/coarse/commands.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delam/coarse/checkpoint.hpp"
#include "delam/coarse/lammps_files.hpp"
#include "delam/coarse/protocol.hpp"
#include "delam/coarse/run.hpp"
#include "delam/coarse/stability.hpp"
#include "delam/coarse/trajectory.hpp"
#include "delam/coarse/vtk.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/common/version.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/scenario/identity.hpp"

namespace delam::coarse {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void print_energies(std::ostream& out, const Energies& e, double kinetic) {
  fmt::print(out,
             "energy (eV): bond {:.10g}  improper {:.10g}  wall {:.10g}  indent {:.10g}  "
             "adhesion {:.10g}  edge_springs {:.10g}  nuclei {:.10g}  potential {:.10g}  kinetic "
             "{:.10g}\n",
             e.bond, e.improper, e.wall, e.indent, e.adhesion, e.edge_springs, e.nuclei,
             e.potential(), kinetic);
}

json energies_json(const Energies& e) {
  return {{"bond", e.bond},     {"improper", e.improper},    {"wall", e.wall},
          {"indent", e.indent}, {"adhesion", e.adhesion},    {"edge_springs", e.edge_springs},
          {"nuclei", e.nuclei}, {"potential", e.potential()}};
}

json parameters_json(const scenario::Scenario& s) {
  const auto& c = s.coarse;
  return {
      {"layers", s.sheet.layers},
      {"boundary", s.sheet.boundary == scenario::Boundary::open ? "open" : "periodic"},
      {"lattice_A", c.lattice},
      {"mass_g_per_mol", c.mass},
      {"k_stretch_eV_per_A2", c.k_stretch * s.sheet.layers},
      {"k_bend_eV_per_rad2", c.k_bend * s.sheet.layers * s.sheet.layers * s.sheet.layers},
      {"bending_kernel", c.bending_kernel == scenario::BendingKernel::lammps ? "lammps" : "exact"},
      {"adhesion_force_eV_per_A", c.adhesion_force},
      {"wall_epsilon_eV_per_A2", c.wall_epsilon},
      {"wall_cutoff_A", c.wall_cutoff},
      {"indent_k_eV_per_A3", c.indent_k},
      {"edge_spring_k_eV_per_A2", c.edge_spring_k},
      {"edge_band_nm", c.edge_band_nm},
      {"damping_eV_ps_per_A2", c.damping},
      {"timestep_ps", c.timestep},
      {"snapshot_interval_steps", c.snapshot_interval},
      {"displacement_tolerance_A", c.displacement_tolerance},
      {"max_steps", c.max_steps},
      {"stress_volume_A3", c.stress_area * c.layer_thickness * s.sheet.layers}};
}

/// Where the run's particles are (the scenario's layout, rotation applied): the run's record of
/// them, read back by `delam measure`.
json particles_json(const scenario::Scenario& s) {
  json out = json::array();
  for (const auto& p : s.particles)
    out.push_back({{"center_nm", {p.center_nm.x, p.center_nm.y}}, {"diameter_nm", p.diameter_nm}});
  return out;
}

}  // namespace

void eval_data_file(const scenario::Scenario& s, const fs::path& data, const fs::path& out,
                    std::ostream& report) {
  const io::LammpsData file = io::read_lammps_data(data);
  System sys = system_from_data(s, file, data.string());
  const StateReport r = report_state(sys);
  write_file_atomically(out, format_state_dump(sys, r));
  fmt::print(report, "{} particles, {} bonds, {} impropers from {}\n", sys.state.x.size(),
             sys.topology.bonds.size(), sys.topology.quads.size(), data.string());
  print_energies(report, r.eval.energy, r.kinetic);
  fmt::print(report, "wrote {}\n", out.string());
}

void run_scenario(const scenario::Scenario& s, const fs::path& dir, const RunOptions& options,
                  std::ostream& report) {
  check_timestep_stability(s);
  StagedDirectory staged(dir, options.resume ? ExistingOutput::resume : ExistingOutput::refuse);
  const fs::path tmp = staged.path();
  if (options.resume) {
    if (!staged.resumed())
      throw Error(fmt::format("{}: nothing to resume (no {} from an interrupted run)", dir.string(),
                              tmp.string()));
    std::ifstream in(tmp / "scenario.toml", std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (text.str() != s.text)
      throw InputError(
          s.source.string(), 0,
          fmt::format("differs from the scenario of the interrupted run in {}", tmp.string()));
  }
  std::int64_t keep_bytes = 0;  // of the trajectory record, at the checkpoint
  if (options.resume && fs::exists(tmp / "checkpoint.bin"))
    keep_bytes = read_checkpoint(tmp / "checkpoint.bin").trajectory_bytes;
  // From here a failure keeps DIR.partial (checkpoint, run.json "failed") for --resume; DIR
  // itself appears only when the run is complete.
  staged.keep_on_failure();
  write_file_atomically(tmp / "scenario.toml", s.text);
  RunManifest manifest;
  manifest.model = "coarse";
  manifest.status = "running";
  write_run_manifest(tmp, manifest);

  System sys = build_flat_sheet(s);
  const auto lattice = scenario::coarse_lattice(s);
  fmt::print(report, "scenario {}: sheet {}\n", s.name, scenario::describe_lattice(s, lattice));
  const auto resolution_notes = scenario::coarse_resolution_notes(s, lattice);
  for (const std::string& note : resolution_notes) fmt::print(report, "  note: {}\n", note);

  // Trajectory frames go to an append-only record (cut back to the checkpoint on --resume) and
  // become trajectory.h5 (H5MD) when the run is complete.
  TrajectoryRecorder recorder(tmp / "trajectory.record", sys.state.x.size(), keep_bytes);
  std::int64_t chunks_seen = 0;
  const FrameSink frames = [&](const System& now, const ChunkStatus& status) {
    if (options.trajectory_every > 0 && chunks_seen++ % options.trajectory_every == 0)
      recorder.record(now, status);
  };

  RunSettings settings;
  settings.trajectory_sync = [&] { return recorder.sync(); };
  settings.integrator = options.integrator;
  settings.steps = options.steps;
  settings.threads = options.threads;
  settings.quiet = options.quiet;
  settings.checkpoint_steps = options.checkpoint_steps;
  settings.checkpoint_minutes = options.checkpoint_minutes;
  if (options.fire_tolerance > 0) settings.fire_tolerance = options.fire_tolerance;
  RunOutcome res;
  try {
    res = run_to_state(sys, s.source_hash, s.coarse, settings, tmp / "checkpoint.bin",
                       options.resume, frames);
  } catch (const std::exception& e) {
    manifest.status = "failed";
    manifest.message = one_line(e.what());
    write_run_manifest(tmp, manifest);
    throw;
  }

  const StateReport state = report_state(sys);
  write_file_atomically(tmp / "final.data",
                        io::format_lammps_data(to_lammps_data(
                            sys, fmt::format("delam {} coarse final state, scenario {}, step {}",
                                             version(), s.name, sys.step))));
  write_file_atomically(tmp / "final.dump", format_state_dump(sys, state));
  // What continues this run in LAMMPS exactly (groups and spring anchors from the start state).
  write_continuation(s, build_flat_sheet(s), sys, tmp, dir.string());
  std::vector<double> trace(sys.state.x.size());
  for (std::size_t i = 0; i < trace.size(); ++i)
    trace[i] =
        stress_to_GPa(sys.model, state.stress[i][0] + state.stress[i][1] + state.stress[i][2]);
  write_vtk(tmp / "final.vtk", sys, sheet_triangles(lattice), trace,
            fmt::format("delam {} coarse final state, scenario {}", version(), s.name));
  recorder.sync();
  ChunkStatus final_status{sys.step, res.chunks, res.last_max_displacement, res.max_force,
                           res.energy};
  write_run_h5md(tmp / "trajectory.h5", recorder.file(), sys, s, state.force, state.stress,
                 final_status);

  double zmin = sys.state.x.empty() ? 0 : sys.state.x[0].z, zmax = zmin;
  for (const Vec3& p : sys.state.x) {
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
  }
  const bool paper_protocol = res.integrator != Integrator::fire;
  json summary = {
      {"format", "delam-coarse-summary"},
      {"version", 1},
      {"delam_version", std::string(version())},
      {"scenario", scenario::identity_json(s)},
      {"integrator", to_string(res.integrator)},
      {"question", paper_protocol
                       ? "the paper's damped protocol (its stop criterion)"
                       : "nearest low-energy equilibrium (FIRE 2.0), not the paper's protocol"},
      {"lattice",
       {{"nx", lattice.nx},
        {"ny", lattice.ny},
        {"particles", lattice.count()},
        {"size_nm", {lattice.size_x() / 10, lattice.size_y() / 10}}}},
      {"parameters", parameters_json(s)},
      {"threads", options.threads},
      {"steps", res.steps},
      {"simulated_time_ps", static_cast<double>(res.steps) * s.coarse.timestep},
      {res.integrator == Integrator::fast ? "fast_extrapolations" : "fire_iterations",
       res.fire_iterations},
      {"criterion",
       {{"met", paper_protocol && res.criterion_met},
        {"snapshot_interval_steps", s.coarse.snapshot_interval},
        {"tolerance_A", s.coarse.displacement_tolerance},
        {"last_max_displacement_A", res.last_max_displacement},
        {"chunks", res.chunks}}},
      {"fire",
       {{"converged", res.fire_converged}, {"force_tolerance_eV_per_A", settings.fire_tolerance}}},
      {"resumed", res.resumed},
      {"notes", resolution_notes},
      {"omega_max_dt", max_angular_frequency(s) * s.coarse.timestep},
      {"wall_seconds", res.wall_seconds},
      {"max_force_eV_per_A", res.max_force},
      {"energy_eV", energies_json(res.energy)},
      {"kinetic_eV", state.kinetic},
      {"z_range_A", {zmin, zmax}},
      {"particles", particles_json(s)},
  };
  write_file_atomically(tmp / "summary.json", summary.dump(2) + "\n");
  manifest.outputs = {{"final_data", "final.data"},
                      {"final_dump", "final.dump"},
                      {"final_vtk", "final.vtk"},
                      {"trajectory_h5md", "trajectory.h5"},
                      {"summary", "summary.json"},
                      {"continue_input", ContinueFiles::input},
                      {"start_data", ContinueFiles::start_data}};
  manifest.status = "complete";
  manifest.message = paper_protocol
                         ? (res.criterion_met ? "criterion met" : "criterion NOT met")
                         : (res.fire_converged ? "FIRE converged" : "FIRE did NOT converge");
  write_run_manifest(tmp, manifest);
  std::error_code ec;
  fs::remove(tmp / "checkpoint.bin", ec);
  fs::remove(recorder.file(), ec);
  staged.commit();
  if (paper_protocol)
    fmt::print(
        report,
        "{}: {} steps{} in {:.1f} s; criterion {} (last max displacement {:.3g} A per {} steps); "
        "max |F| {:.3g} eV/A\n",
        to_string(res.integrator), res.steps,
        res.integrator == Integrator::fast
            ? fmt::format(" ({} extrapolations)", res.fire_iterations)
            : "",
        res.wall_seconds, res.criterion_met ? "met" : "NOT met", res.last_max_displacement,
        s.coarse.snapshot_interval, res.max_force);
  else
    fmt::print(
        report, "fire: {} iterations in {:.1f} s; {} (max |F| {:.3g} eV/A, tolerance {:.3g})\n",
        res.fire_iterations, res.wall_seconds, res.fire_converged ? "converged" : "NOT converged",
        res.max_force, settings.fire_tolerance);
  print_energies(report, res.energy, state.kinetic);
  fmt::print(report, "results written to {}\n", fs::absolute(dir).string());
}

void export_lammps(const scenario::Scenario& s, const fs::path& dir, std::ostream& report) {
  check_timestep_stability(s);
  StagedDirectory staged(dir, ExistingOutput::refuse);
  System sys = build_flat_sheet(s);
  write_lammps_deck(s, sys, staged.path(), dir.string());
  write_file_atomically(staged.path() / "scenario.toml", s.text);
  RunManifest manifest;
  manifest.model = "coarse-lammps";
  manifest.outputs = {
      {"input", DeckFiles::input},  {"model", DeckFiles::model},  {"start_data", DeckFiles::data},
      {"final_data", "final.data"}, {"final_dump", "final.dump"}, {"trajectory_dump", "traj.dump"},
      {"log", "log.lammps"}};
  manifest.status = "generated";
  manifest.message = "run it with: lmp -in in.coarse.lmp (in this directory)";
  write_run_manifest(staged.path(), manifest);
  staged.commit();
  fmt::print(
      report,
      "LAMMPS deck for scenario {} ({} particles) written to {}\n  run: cd {} && lmp -in {}\n",
      s.name, sys.state.x.size(), dir.string(), dir.string(), DeckFiles::input);
}

}  // namespace delam::coarse
