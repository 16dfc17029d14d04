#include "delam/atomistic/commands.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "delam/atomistic/deck.hpp"
#include "delam/atomistic/run_monitor.hpp"
#include "delam/atomistic/setup.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/process.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/common/slurm_syntax.hpp"
#include "delam/common/version.hpp"
#include "delam/io/lammps_dump.hpp"
#include "delam/scenario/toml_reader.hpp"

namespace delam::atomistic {
namespace fs = std::filesystem;
using clock = std::chrono::steady_clock;
using scenario::AtomisticModel;

namespace {

double seconds_since(clock::time_point t0) {
  return std::chrono::duration<double>(clock::now() - t0).count();
}

std::map<std::string, std::string> run_outputs(AtomisticModel model) {
  std::map<std::string, std::string> out = {{"input", RunFiles::input},
                                            {"system", RunFiles::system},
                                            {"substrate", RunFiles::substrate},
                                            {"start_data", RunFiles::start_data},
                                            {"geometry", RunFiles::setup},
                                            {"airebo_potential", RunFiles::airebo},
                                            {"final_dump", RunFiles::final_dump},
                                            {"final_data", RunFiles::final_data},
                                            {"trajectory_dump", RunFiles::trajectory},
                                            {"log", RunFiles::log},
                                            {"summary", RunFiles::summary}};
  if (model == AtomisticModel::silicon) out["tersoff_potential"] = RunFiles::tersoff;
  return out;
}

std::string frame_note(const scenario::Scenario& s) {
  return fmt::format(
      "frame: A, sheet centre x = y = 0, x = armchair, substrate plane z = 0 ({}), particle layout "
      "rotated {} deg (see setup.json)",
      s.atomistic.model == AtomisticModel::lj_wall ? "LJ wall" : "top Si layer",
      s.atomistic.particle_rotation_deg);
}

void copy_into_place(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec)
    throw Error(fmt::format("{}: cannot copy to {}: {}", from.string(), to.string(), ec.message()));
}

}  // namespace

fs::path potential_directory(const fs::path& requested) {
  if (!requested.empty()) return requested;
  if (const char* env = std::getenv("LAMMPS_POTENTIALS"); env && *env) return env;
  return "/usr/share/lammps/potentials";
}

GenerateReport generate(const scenario::Scenario& s, const fs::path& dir,
                        const GenerateOptions& options, std::ostream& report) {
  const auto t0 = clock::now();
  const fs::path potentials = potential_directory(options.potentials);
  const fs::path airebo = potentials / "CH.airebo", stock_tersoff = potentials / "SiC.tersoff";
  const bool b = s.atomistic.model == AtomisticModel::silicon;
  for (const fs::path& f :
       b ? std::vector<fs::path>{airebo, stock_tersoff} : std::vector<fs::path>{airebo}) {
    std::error_code ec;
    if (!fs::is_regular_file(f, ec))
      throw Error(fmt::format(
          "{}: potential file not found (set --potentials DIR or LAMMPS_POTENTIALS)", f.string()));
  }
  // Checked before anything is written, so a setup is never marked "generated" with a potential
  // file LAMMPS cannot read.
  check_airebo_file(airebo);
  const std::string tersoff = b ? derived_tersoff_file(stock_tersoff) : std::string();
  const AtomisticSetup set = build_setup(s);

  StagedDirectory staged(dir, ExistingOutput::refuse);
  const fs::path tmp = staged.path();
  const std::string dir_name = dir.string();
  write_data_file(tmp / RunFiles::start_data, set,
                  fmt::format("delam {} atomistic-{} start: {}; {} C + {} Si; run: {}", version(),
                              to_string(set.model), scenario_origin(s), set.sheet_atoms,
                              set.slab_atoms + set.particle_atoms, run_command(dir_name)));
  write_file_atomically(tmp / RunFiles::system, format_system_lmp(s, set, dir_name));
  write_file_atomically(tmp / RunFiles::substrate, format_substrate_lmp(s, set, dir_name));
  write_file_atomically(tmp / RunFiles::input, format_protocol_lmp(s, set, dir_name));
  write_file_atomically(tmp / RunFiles::setup, format_setup_json(s, set));
  copy_into_place(airebo, tmp / RunFiles::airebo);
  if (b) write_file_atomically(tmp / RunFiles::tersoff, tersoff);
  write_file_atomically(tmp / "scenario.toml", s.text);
  RunManifest manifest;
  manifest.model = fmt::format("atomistic-{}", to_string(set.model));
  manifest.outputs = run_outputs(set.model);
  manifest.status = "generated";
  manifest.message = fmt::format("generated, not run: delam atomistic run {} (or: {}); {}",
                                 dir_name, run_command(dir_name), frame_note(s));
  write_run_manifest(tmp, manifest);
  staged.commit();

  GenerateReport r;
  r.atoms = set.atom_count();
  r.sheet_atoms = set.sheet_atoms;
  r.substrate_atoms = set.slab_atoms + set.particle_atoms;
  r.seconds = seconds_since(t0);
  fmt::print(report, "atomistic-{} setup for scenario {}: sheet {}\n", to_string(set.model), s.name,
             describe_lattice(s, set.lattice));
  if (b)
    fmt::print(report, "  frozen Si: {} slab + {} particle atoms (strain {:.2e} x {:.2e})\n",
               set.slab_atoms, set.particle_atoms, set.silicon.strain_x, set.silicon.strain_y);
  fmt::print(
      report, "  {} atoms, {} particles ({} periodic images); sheet starts at z = {:.3f} A\n",
      r.atoms, set.primary_spheres(), set.spheres.size() - set.primary_spheres(), set.start_height);
  if (!s.nuclei.empty())
    fmt::print(report, "  note: [[nuclei]] apply to the coarse model only; ignored here\n");
  fmt::print(report,
             "  written to {} in {:.2f} s\n  run: delam atomistic run {} [--np N]   or: {}\n",
             dir_name, r.seconds, dir_name, run_command(dir_name));
  return r;
}

namespace {

/// The manifest of an atomistic run directory and the scenario it was generated from.
struct RunDirectory {
  fs::path dir;
  RunManifest manifest;
  scenario::Scenario scenario;

  void mark(const std::string& status, const std::string& message) {
    manifest.status = status;
    manifest.message = message;
    write_run_manifest(dir, manifest);
  }
  [[noreturn]] void fail(const std::string& message) {
    try {
      mark("failed", message);
    } catch (const std::exception&) {
    }
    throw Error(message);
  }
};

RunDirectory open_run_directory(const fs::path& dir) {
  RunDirectory rd{dir, read_run_manifest(dir), {}};
  if (rd.manifest.model != "atomistic-A" && rd.manifest.model != "atomistic-B")
    throw InputError((dir / "run.json").string(), 0, "model", rd.manifest.model,
                     "not an atomistic run directory (expected atomistic-A or atomistic-B)");
  rd.scenario = scenario::read_scenario(dir / rd.manifest.scenario);
  return rd;
}

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

/// LAMMPS writes the final dump and data file under these names; they are moved into place
/// only after the run completed and the dump was read back whole.
const std::string kPartialDump = std::string(RunFiles::final_dump) + ".partial";
const std::string kPartialData = std::string(RunFiles::final_data) + ".partial";

/// Refuses (run.json "failed") a run directory that lacks a file the deck reads (the input,
/// system, substrate, start data, the AIREBO potential and for model B the Tersoff one): the deck
/// itself is broken.
void check_deck_files(RunDirectory& rd, bool model_b) {
  std::vector<std::string> needed{RunFiles::input, RunFiles::system, RunFiles::substrate,
                                  RunFiles::start_data, RunFiles::airebo};
  if (model_b) needed.emplace_back(RunFiles::tersoff);
  for (const auto& f : needed) {
    std::error_code ec;
    if (!fs::is_regular_file(rd.dir / f, ec))
      rd.fail(fmt::format(
          "{}: missing{} (regenerate with delam atomistic generate)", (rd.dir / f).string(),
          f == RunFiles::airebo || f == RunFiles::tersoff ? " potential file" : ""));
  }
}

/// The LAMMPS command line: [mpirun -np N] lmp -in the deck -log the log -nocite, the final
/// outputs redirected to their .partial names, then the user's -var NAME VALUE pairs; refuses
/// when lmp or, for --np > 1, the MPI launcher is not found, before the work: run.json is left
/// as it was (a deck that could not start has not failed).
std::vector<std::string> lammps_command(const RunOptions& opt) {
  const auto lmp = find_executable(opt.lmp);
  if (!lmp)
    throw Error(fmt::format(
        "--lmp = {}: LAMMPS executable not found (install lammps or pass --lmp PATH)", opt.lmp));
  std::vector<std::string> argv;
  if (opt.np > 1) {
    const auto mpirun = find_executable(opt.mpirun);
    if (!mpirun)
      throw Error(fmt::format("--mpirun = {}: MPI launcher not found (needed for --np {})",
                              opt.mpirun, opt.np));
    argv = {mpirun->string(), "-np", std::to_string(opt.np)};
  }
  argv.insert(argv.end(), {lmp->string(), "-in", RunFiles::input, "-log", RunFiles::log, "-nocite",
                           "-var", "final_dump", kPartialDump, "-var", "final_data", kPartialData});
  for (const auto& [name, value] : opt.vars) argv.insert(argv.end(), {"-var", name, value});
  return argv;
}

/// Removes the outputs of an earlier run (log, trajectory, final dump and data, summary and
/// their .partial names), so that nothing stale is taken for this run's.
void remove_previous_outputs(const fs::path& dir) {
  for (const char* f : {RunFiles::log, RunFiles::trajectory, RunFiles::final_dump,
                        RunFiles::final_data, RunFiles::summary})
    remove_quietly(dir / f);
  remove_quietly(dir / kPartialDump);
  remove_quietly(dir / kPartialData);
}

/// A failed run: the .partial outputs removed, run.json "failed" with why and the log's path.
[[noreturn]] void fail_run(RunDirectory& rd, const std::string& why) {
  remove_quietly(rd.dir / kPartialDump);
  remove_quietly(rd.dir / kPartialData);
  rd.fail(fmt::format("{} (log: {})", why, (rd.dir / RunFiles::log).string()));
}

/// Fails the run unless LAMMPS ended cleanly: no error line, exit status 0, the log complete
/// ("Total wall time" and "delam-complete"); says where it stopped (stage, step).
void check_lammps_ended(RunDirectory& rd, const RunMonitor& monitor, const ProcessResult& result) {
  const std::string where =
      monitor.stage() == 0 ? std::string("before stage 1 (reading the setup)")
                           : fmt::format("at stage {}, step {}", monitor.stage(), monitor.step());
  if (monitor.error()) fail_run(rd, fmt::format("LAMMPS failed {}: {}", where, *monitor.error()));
  if (!result.ok()) fail_run(rd, fmt::format("LAMMPS {} {}", result.describe(), where));
  if (!monitor.finished() || !monitor.complete())
    fail_run(rd,
             fmt::format("LAMMPS output ends without {} (truncated run) {}",
                         monitor.finished() ? "\"delam-complete\"" : "\"Total wall time\"", where));
}

/// Moves the final dump and data file into place after checking them: the dump must be one
/// non-empty frame (every sheet atom), the data file must exist. Returns the dump's atom count.
std::int64_t accept_final_outputs(RunDirectory& rd) {
  const fs::path& dir = rd.dir;
  std::int64_t sheet_atoms = 0;
  try {
    const auto frames = io::read_dump((dir / kPartialDump).string());
    sheet_atoms = static_cast<std::int64_t>(frames.back().ids.size());
    if (frames.size() != 1 || sheet_atoms == 0)
      fail_run(rd, fmt::format("{}: expected one non-empty frame", kPartialDump));
  } catch (const InputError& e) {
    fail_run(rd, fmt::format("final dump unreadable: {}", e.what()));
  }
  std::error_code ec;
  if (!fs::is_regular_file(dir / kPartialData, ec))
    fail_run(rd, fmt::format("{}: not written", kPartialData));
  fs::rename(dir / kPartialDump, dir / RunFiles::final_dump, ec);
  if (!ec) fs::rename(dir / kPartialData, dir / RunFiles::final_data, ec);
  if (ec) fail_run(rd, fmt::format("cannot move the final outputs into place: {}", ec.message()));
  return sheet_atoms;
}

/// summary.json (format delam-atomistic-summary, version 1): the command, ranks, wall time, the
/// minimised sheet, contact, relaxation and final state as the log reported them (A, eV, ps).
nlohmann::json run_summary(const RunDirectory& rd, const RunOptions& opt,
                           const std::vector<std::string>& argv, const RunMonitor& monitor,
                           const RunResult& r, std::int64_t sheet_atoms) {
  const auto& p = rd.scenario.atomistic.protocol;
  return {{"format", "delam-atomistic-summary"},
          {"version", 1},
          {"delam_version", std::string(version())},
          {"model", rd.manifest.model},
          {"command", argv},
          {"ranks", opt.np},
          {"wall_seconds", r.seconds},
          {"final_step", r.final_step},
          {"sheet_atoms_in_final_dump", sheet_atoms},
          {"minimized",
           {{"sheet_energy_per_atom_eV", monitor.minimized_energy_per_atom},
            {"lx_A", monitor.minimized_lx},
            {"ly_A", monitor.minimized_ly}}},
          {"contact",
           {{"reached", r.contact_reached},
            {"step", monitor.contact_step},
            {"target_fraction", p.contact_fraction},
            {"contact_distance_A", p.contact_distance},
            {"particle_clearance_radii", p.particle_clearance}}},
          {"relax",
           {{"met", r.relax_met},
            {"step", monitor.relax_step},
            {"max_displacement_A", r.max_displacement},
            {"sheet_drift_A_per_ps", monitor.drift},
            {"displacement_relative_to", "sheet centre of mass"},
            {"motion_interval_steps", p.motion_interval},
            {"motion_tolerance_A", p.motion_tolerance}}},
          {"final",
           {{"contacted_fraction", r.contacted},
            {"away_atoms", r.away_atoms},
            {"substrate_energy_eV", monitor.e_substrate},
            {"potential_energy_eV", monitor.potential_energy}}}};
}

/// run.json's message and the report's last line: the final step, whether contact was reached
/// and the relaxation met, the contacted fraction and the frame; says so when the deck stopped
/// before stage 4 (last_stage).
std::string completion_message(const RunDirectory& rd, const RunMonitor& monitor,
                               const RunResult& r) {
  const auto& p = rd.scenario.atomistic.protocol;
  const std::string partial =
      monitor.stage() < 4 ? fmt::format(
                                " (stopped after stage {} by the deck variable last_stage: not the "
                                "protocol's final state)",
                                monitor.stage())
                          : std::string();
  return fmt::format(
      "complete at step {}{}: contact {} (step {}), relaxation {} (max displacement {:.3g} A per "
      "{} steps, "
      "tolerance {}; sheet sliding at {:.2g} A/ps); contacted fraction {:.4f} of {} sheet atoms "
      "away from the particles (below z = {} A); {}",
      r.final_step, partial, r.contact_reached ? "reached" : "NOT reached", monitor.contact_step,
      r.relax_met ? "met" : "NOT met", r.max_displacement, p.motion_interval, p.motion_tolerance,
      monitor.drift, r.contacted, r.away_atoms, p.contact_distance, frame_note(rd.scenario));
}

}  // namespace

RunResult run(const fs::path& dir, const RunOptions& opt, std::ostream& report) {
  const auto t0 = clock::now();
  RunDirectory rd = open_run_directory(dir);
  const bool b = rd.manifest.model == "atomistic-B";
  if (rd.manifest.status == "complete" && !opt.force)
    throw Error(fmt::format(
        "{}: already complete (run.json); --force runs it again and replaces its results",
        dir.string()));

  // everything the deck reads must be there before anything starts
  check_deck_files(rd, b);
  const std::vector<std::string> argv = lammps_command(opt);
  remove_previous_outputs(dir);

  std::string command;
  for (const auto& a : argv) command += (command.empty() ? "" : " ") + a;
  rd.mark("running", fmt::format("running: {} (in {})", command, dir.string()));
  // From here any exception (LAMMPS failing, an unreadable dump, std::bad_alloc, ...) leaves
  // run.json "failed" with the reason.
  RunResult r;
  std::string message;
  run_with_failure_status(dir, rd.manifest, [&] {
    // A Ctrl-C also reaches LAMMPS (same foreground process group); a signal sent to delam alone
    // does not stop it.
    RunManifest interrupted = rd.manifest;
    interrupted.message =
        fmt::format("interrupted: delam was stopped by a signal while LAMMPS ran (log: {})",
                    (dir / RunFiles::log).string());
    const InterruptedRunGuard guard(dir, interrupted);
    if (!opt.quiet) fmt::print(report, "running: {}\n  in {}\n", command, dir.string());

    RunMonitor monitor([&](const std::string& line) {
      if (!opt.quiet) std::fprintf(stderr, "%s\n", line.c_str());
    });
    monitor.contact_target = rd.scenario.atomistic.protocol.contact_fraction;
    monitor.motion_target = rd.scenario.atomistic.protocol.motion_tolerance;
    ProcessOptions popt;
    popt.working_dir = dir;
    ProcessResult result;
    try {
      result = run_process(argv, popt, [&](std::string_view line) { monitor.line(line); });
    } catch (const Error& e) {
      rd.fail(e.what());
    }
    check_lammps_ended(rd, monitor, result);
    const std::int64_t sheet_atoms = accept_final_outputs(rd);

    r.final_step = monitor.final_step;
    r.contact_reached = monitor.contact_reached;
    r.relax_met = monitor.relax_met;
    r.contacted = monitor.contacted;
    r.away_atoms = monitor.away_atoms;
    r.max_displacement = monitor.max_displacement;
    r.seconds = seconds_since(t0);
    write_file_atomically(dir / RunFiles::summary,
                          run_summary(rd, opt, argv, monitor, r, sheet_atoms).dump(2) + "\n");
    message = completion_message(rd, monitor, r);
    rd.mark("complete", message);
  });
  fmt::print(report, "{}\nresults in {} ({:.1f} s)\n", message, dir.string(), r.seconds);
  return r;
}

void emit_slurm(const fs::path& dir, const SlurmOptions& o, std::ostream& report) {
  RunDirectory rd = open_run_directory(dir);
  if (o.launcher != "srun" && o.launcher != "mpirun")
    throw InputError("--launcher", 0, "launcher", o.launcher, "expected srun or mpirun");
  if (o.nodes < 1 || o.ntasks < o.nodes)
    throw InputError("--ntasks", 0, "ntasks", std::to_string(o.ntasks),
                     "need at least one task per node");
  // Every value below goes into the script: names and the time into #SBATCH lines (sbatch's
  // syntax, no quoting possible), modules and lmp as quoted bash words. Refused before writing.
  const std::string job = fmt::format("delam-{}-{}", rd.scenario.name, rd.manifest.model);
  check_slurm_name("job name (from the scenario name)", job, false);
  slurm_time_seconds("--time", o.time);
  if (!o.partition.empty()) check_slurm_name("--partition", o.partition, true);
  if (!o.account.empty()) check_slurm_name("--account", o.account, false);
  for (const auto& m : o.modules) check_module_name("--module", m);
  check_script_word("--lmp", o.lmp);
  const fs::path abs = fs::absolute(dir);
  fmt::memory_buffer b;
  auto put = [&]<class... A>(fmt::format_string<A...> f, A&&... a) {
    fmt::format_to(std::back_inserter(b), f, std::forward<A>(a)...);
  };
  put("#!/bin/bash\n");
  put("#SBATCH --job-name={}\n", job);
  put("#SBATCH --nodes={}\n#SBATCH --ntasks={}\n#SBATCH --time={}\n", o.nodes, o.ntasks, o.time);
  if (!o.partition.empty()) put("#SBATCH --partition={}\n", o.partition);
  if (!o.account.empty()) put("#SBATCH --account={}\n", o.account);
  put("#SBATCH --output=slurm-%j.out\n");
  put("# delam {} {} deck for {}; submit with: cd {} && sbatch {}\n", version(), rd.manifest.model,
      scenario_origin(rd.scenario), abs.string(), RunFiles::slurm);
  put("# Runs the deck unmodified; writes log.lammps, traj.dump, final.dump, final.data in this "
      "directory.\n");
  put("set -euo pipefail\n");
  for (const auto& m : o.modules) put("module load {}\n", shell_word(m));
  put("cd \"${{SLURM_SUBMIT_DIR:-.}}\"\n");
  put("[ -f {} ] || {{ echo \"job.slurm: submit from the run directory ({} not found in $PWD)\" "
      ">&2; exit 1; }}\n",
      RunFiles::input, RunFiles::input);
  if (o.launcher == "srun")
    put("srun {} -in {} -log {} -nocite\n", shell_word(o.lmp), RunFiles::input, RunFiles::log);
  else
    put("mpirun -np \"${{SLURM_NTASKS:-{}}}\" {} -in {} -log {} -nocite\n", o.ntasks,
        shell_word(o.lmp), RunFiles::input, RunFiles::log);
  write_file_atomically(dir / RunFiles::slurm, fmt::to_string(b));
  fs::permissions(dir / RunFiles::slurm, fs::perms::owner_exec | fs::perms::group_exec,
                  fs::perm_options::add);
  rd.manifest.outputs["slurm_script"] = RunFiles::slurm;
  write_run_manifest(dir, rd.manifest);
  fmt::print(report, "sbatch script written: {}\n  submit: cd {} && sbatch {}\n",
             (dir / RunFiles::slurm).string(), abs.string(), RunFiles::slurm);
}

}  // namespace delam::atomistic
