#include "delam/coarse/commands.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "delam/coarse/checkpoint.hpp"
#include "delam/coarse/constants.hpp"
#include "delam/coarse/from_run.hpp"
#include "delam/coarse/lammps_files.hpp"
#include "delam/coarse/protocol.hpp"
#include "delam/coarse/run.hpp"
#include "delam/coarse/stability.hpp"
#include "delam/coarse/trajectory.hpp"
#include "delam/coarse/vtk.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/memory_budget.hpp"
#include "delam/common/output_path.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/common/version.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/scenario/identity.hpp"

namespace delam::coarse {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void print_energies(std::ostream& out, const Energies& e, double kinetic) {
  std::string line = "energy (eV):";
  for (const TermInfo& t : kTerms) line += fmt::format(" {} {:.10g} ", t.name, e.*t.energy);
  fmt::print(out, "{} potential {:.10g}  kinetic {:.10g}\n", line, e.potential(), kinetic);
}

json energies_json(const Energies& e) {
  json j;
  for (const TermInfo& t : kTerms) j[std::string(t.name)] = e.*t.energy;
  j["potential"] = e.potential();
  return j;
}

/// The lj adhesion's resolved parameters (constant-adhesion summaries stay as they were).
json lj_adhesion_json(const scenario::Scenario& s) {
  const auto& c = s.coarse;
  return {{"adhesion", "lj"},
          {"adhesion_lj_epsilon_eV", c.adhesion_lj_epsilon},
          {"adhesion_lj_sigma_A", c.adhesion_lj_sigma},
          {"adhesion_lj_cutoff_A", c.adhesion_lj_cutoff},
          {"adhesion_lj_carbons_per_particle", scenario::lj_carbons_per_particle(s)},
          {"approach_force_eV_per_A", c.approach_force}};
}

/// The model's constants (s is coarsened: its [coarse] holds the derived per-particle values).
json parameters_json(const scenario::Scenario& s, double coarsening) {
  const auto& c = s.coarse;
  const Constants k = derive_constants(s);
  json j = {
      {"coarsening", coarsening},
      {"layers", s.sheet.layers},
      {"boundary", s.sheet.boundary == scenario::Boundary::open ? "open" : "periodic"},
      {"lattice_A", c.lattice},
      {"mass_g_per_mol", c.mass},
      {"k_stretch_eV_per_A2", k.k_s},
      {"k_bend_eV_per_rad2", k.k_b},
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
      {"stress_volume_A3", k.stress_volume}};
  if (c.adhesion == scenario::AdhesionKind::lj) j.update(lj_adhesion_json(s));
  return j;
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

void eval_data_file(const scenario::Scenario& input, const fs::path& data, const fs::path& out_path,
                    std::ostream& report) {
  const scenario::Scenario s = coarsened(input);
  // Refused before reading: an output that is one of the inputs (or a directory, a dangling link).
  const fs::path out = normalize_output_path(out_path.string(), OutputKind::file,
                                             {{"--data", data}, {"SCENARIO", s.source}});
  const io::LammpsData file = io::read_lammps_data(data);
  System sys = system_from_data(s, file, data.string());
  const StateReport r = report_state(sys);
  write_file_atomically(out, format_state_dump(sys, r));
  fmt::print(report, "{} particles, {} bonds, {} impropers from {}\n", sys.state.x.size(),
             sys.topology.bonds.size(), sys.topology.quads.size(), data.string());
  print_energies(report, r.eval.energy, r.kinetic);
  fmt::print(report, "wrote {}\n", out.string());
}

namespace {

/// How the run ended, in the words of summary.json ("stopped_by") and of run.json / the last line.
struct Ending {
  std::string stopped_by;  ///< "criterion", "--steps", "coarse.max_steps", "fire_tolerance", ...
  std::string message;     ///< one line for run.json and the report
};

Ending ending_of(const RunOutcome& res, const RunOptions& options, const scenario::Scenario& s,
                 double fire_tolerance) {
  const std::string steps = options.run.steps ? fmt::format("--steps {}", *options.run.steps) : "";
  if (res.integrator == Integrator::fire) {
    if (res.fire_converged)
      return {"fire_tolerance", fmt::format("FIRE converged (max |F| {:.3g} < {:.3g} eV/A)",
                                            res.max_force, fire_tolerance)};
    if (res.stopped_by_steps)
      return {"--steps", fmt::format("stopped by {} before FIRE converged (max |F| {:.3g} eV/A)",
                                     steps, res.max_force)};
    return {"fire_iterations",
            fmt::format("FIRE did NOT converge after {} iterations (max |F| {:.3g} eV/A)",
                        res.fire_iterations, res.max_force)};
  }
  if (res.criterion_met) return {"criterion", "criterion met"};
  if (res.stopped_by_steps)
    return {"--steps",
            fmt::format("stopped by {} before the criterion (criterion NOT met)", steps)};
  return {"coarse.max_steps",
          fmt::format("criterion NOT met: stopped at coarse.max_steps = {}", s.coarse.max_steps)};
}

/// The --resume preconditions, checked before anything is written (a refused resume leaves
/// DIR.partial exactly as it was; StagedDirectory never removes a resumed directory): there is
/// an interrupted run, of this very scenario text, and its checkpoint (if any) continues this
/// run. Returns the length of the trajectory record at the checkpoint, bytes (0: start afresh).
std::int64_t check_resume(const scenario::Scenario& s, const StagedDirectory& staged,
                          const RunOptions& options, const System& sys) {
  const fs::path tmp = staged.path();
  staged.require_resumable(s.text, s.source);
  if (!fs::exists(tmp / "checkpoint.bin")) return 0;
  const Checkpoint ck = read_checkpoint(tmp / "checkpoint.bin");
  check_checkpoint_matches(ck, tmp / "checkpoint.bin", s.source_hash,
                           to_string(options.run.integrator), sys.state.x.size());
  return ck.trajectory_bytes;
}

/// The start state (the flat sheet, step 0) as the trajectory's first frame, with its potential
/// energy (eV) and max |F| (eV/A) from the potential terms only, as ChunkStatus::max_force.
void record_start_frame(const System& sys, TrajectoryRecorder& recorder) {
  std::vector<Vec3> start_force(sys.state.x.size());
  EvalOptions eval_options;
  eval_options.damping = false;
  ChunkStatus start;
  start.step = sys.step;
  start.energy = evaluate_reference(sys, start_force, eval_options).energy;
  for (const Vec3& f : start_force) start.max_force = std::max(start.max_force, norm(f));
  recorder.record(sys, start);
}

/// The integrator settings of the command-line options; checkpoints record the trajectory
/// length (recorder.sync()).
RunSettings run_settings(const RunOptions& options, TrajectoryRecorder& recorder) {
  RunSettings settings = options.run;
  settings.trajectory_sync = [&recorder] { return recorder.sync(); };
  return settings;
}

/// The final state's files in tmp: final.data (LAMMPS data), final.dump (forces, per-particle
/// energy and stress), the LAMMPS continuation (groups and spring anchors from the start state),
/// final.vtu (stress trace, GPa) and trajectory.h5 (H5MD: the recorded frames and the final one).
void write_final_state(const scenario::Scenario& s, const System& sys, const StateReport& state,
                       const scenario::SheetLattice& lattice, const RunOutcome& res,
                       TrajectoryRecorder& recorder, const fs::path& tmp, const fs::path& dir) {
  write_file_atomically(tmp / "final.data",
                        io::format_lammps_data(to_lammps_data(
                            sys, fmt::format("delam {} coarse final state, scenario {}, step {}",
                                             version(), s.name, sys.step))));
  write_file_atomically(tmp / "final.dump", format_state_dump(sys, state));
  write_continuation(s, build_flat_sheet(s), sys, tmp, dir.string());
  std::vector<double> trace(sys.state.x.size());
  for (std::size_t i = 0; i < trace.size(); ++i)
    trace[i] =
        stress_to_GPa(sys.model, state.stress[i][0] + state.stress[i][1] + state.stress[i][2]);
  write_vtu(tmp / "final.vtu", sys, sheet_triangles(lattice), trace,
            fmt::format("delam {} coarse final state, scenario {}", version(), s.name));
  recorder.sync();
  ChunkStatus final_status{sys.step, res.chunks, res.last_max_displacement, res.max_force,
                           res.energy};
  write_run_h5md(tmp / "trajectory.h5", recorder.file(), sys, s, state.force, state.stress,
                 final_status);
}

/// summary.json (format delam-coarse-summary, version 1): the scenario identity, integrator and
/// question answered, lattice, parameters, how the run ended, the criterion, FIRE, energies (eV),
/// z range (A) and the particles.
json run_summary(const scenario::Scenario& s, const System& sys, const StateReport& state,
                 const scenario::SheetLattice& lattice, const RunOutcome& res,
                 const RunOptions& options, const Ending& ending, double fire_tolerance,
                 const std::vector<std::string>& resolution_notes, double coarsening) {
  double zmin = sys.state.x.empty() ? 0 : sys.state.x[0].z, zmax = zmin;
  for (const Vec3& p : sys.state.x) {
    zmin = std::min(zmin, p.z);
    zmax = std::max(zmax, p.z);
  }
  const bool paper_protocol = res.integrator != Integrator::fire;
  return {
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
      {"parameters", parameters_json(s, coarsening)},
      {"threads", options.run.threads},
      {"steps", res.steps},
      {"steps_requested", options.run.steps ? json(*options.run.steps) : json(nullptr)},
      {"stopped_by", ending.stopped_by},
      {"status_message", ending.message},
      {"simulated_time_ps", static_cast<double>(res.steps) * s.coarse.timestep},
      {res.integrator == Integrator::fast ? "fast_extrapolations" : "fire_iterations",
       res.fire_iterations},
      {"criterion",
       {{"met", paper_protocol && res.criterion_met},
        {"snapshot_interval_steps", s.coarse.snapshot_interval},
        {"tolerance_A", s.coarse.displacement_tolerance},
        {"last_max_displacement_A", res.last_max_displacement},
        {"chunks", res.chunks}}},
      {"fire", {{"converged", res.fire_converged}, {"force_tolerance_eV_per_A", fire_tolerance}}},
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
}

/// The report's closing lines: the energies, where the results are and, last, how the run ended
/// (a run that did not meet its criterion says so).
void print_run_end(std::ostream& report, const scenario::Scenario& s, const fs::path& dir,
                   const RunOutcome& res, const StateReport& state, const std::string& message,
                   double fire_tolerance) {
  const bool paper_protocol = res.integrator != Integrator::fire;
  print_energies(report, res.energy, state.kinetic);
  fmt::print(report, "results written to {}\n", fs::absolute(dir).string());
  if (paper_protocol)
    fmt::print(report,
               "{}: {} steps{} in {:.1f} s; {} (last max displacement {:.3g} A per {} steps); "
               "max |F| {:.3g} eV/A\n",
               to_string(res.integrator), res.steps,
               res.integrator == Integrator::fast
                   ? fmt::format(" ({} extrapolations)", res.fire_iterations)
                   : "",
               res.wall_seconds, message, res.last_max_displacement, s.coarse.snapshot_interval,
               res.max_force);
  else
    fmt::print(report, "fire: {} iterations in {:.1f} s; {} (tolerance {:.3g} eV/A)\n",
               res.fire_iterations, res.wall_seconds, message, fire_tolerance);
}

/// run.json's provenance of the start state: empty for the flat start; for --from the source
/// run (absolute path), its scenario and lattice, and that velocities start at zero.
std::map<std::string, std::string> start_provenance(const std::optional<FromRunStart>& from) {
  if (!from) return {};
  return {{"start", "from_run"},
          {"from_run", from->run.string()},
          {"from_scenario", from->scenario_name},
          {"from_scenario_hash", fmt::format("{:016x}", from->scenario_hash)},
          {"from_lattice_A", fmt::format("{:g}", from->lattice_A)},
          {"from_particles", std::to_string(from->particles)},
          {"velocities", "zero (not carried from the source run)"},
          {"start_state",
           fmt::format("the final state of {} (lattice {:g} A, {} particles), interpolated "
                       "(piecewise linear) onto this lattice",
                       from->run.string(), from->lattice_A, from->particles)}};
}

/// A --resume continues from the start it began with: the same --from (or none).
void check_resume_start(const StagedDirectory& staged,
                        const std::map<std::string, std::string>& provenance) {
  std::error_code ec;
  // No run.json: killed before it was written, before anything ran; any start will do.
  if (!fs::exists(staged.path() / "run.json", ec)) return;
  const RunManifest before = read_run_manifest(staged.path());
  const auto was = before.provenance.find("from_run");
  const std::string was_from = was == before.provenance.end() ? "" : was->second;
  const auto now = provenance.find("from_run");
  const std::string now_from = now == provenance.end() ? "" : now->second;
  if (was_from != now_from)
    throw InputError((staged.path() / "run.json").string(), 0, "provenance.from_run",
                     was_from.empty() ? "(none: the flat start)" : was_from,
                     now_from.empty() ? "the run started --from this run: give the same --from"
                                      : fmt::format("the run did not start --from {}: resume "
                                                    "it with the start it began with",
                                                    now_from));
}

/// The sheet's memory, estimated from the lattice before build_flat_sheet allocates it
/// (kCoarseBytesPerParticle per particle, the measured peak slope), refused with the numbers
/// when it exceeds what this machine allows (memory_budget.hpp).
void check_sheet_memory(const scenario::Scenario& s) {
  const double a = s.coarse.lattice, rows = a * std::sqrt(3.0) / 2;
  const double particles = (s.sheet.size_A().x / a) * (s.sheet.size_A().y / rows);
  check_memory_estimate(
      "coarse.lattice", fmt::format("{}", a), particles * scenario::kCoarseBytesPerParticle,
      fmt::format("{:.3g} particles of the {} x {} nm sheet at ~{} bytes each", particles,
                  s.sheet.size_nm.x, s.sheet.size_nm.y, scenario::kCoarseBytesPerParticle));
}

}  // namespace

void run_scenario(const scenario::Scenario& input, const fs::path& dir, const RunOptions& options,
                  std::ostream& report) {
  check_timestep_stability(input);
  const scenario::Scenario s = coarsened(input);  // the model's constants from here on
  check_sheet_memory(s);
  // --from: the other run is read, checked and interpolated before anything is written.
  std::optional<FromRunStart> from;
  if (!options.from.empty()) from = load_from_run(options.from, s, scenario::coarse_lattice(s));
  StagedDirectory staged(dir, options.resume ? ExistingOutput::resume : ExistingOutput::refuse);
  const fs::path tmp = staged.path();
  System sys = build_flat_sheet(s);  // model groups and spring anchors from the flat start
  // Everything --resume needs is checked before anything is written.
  const std::int64_t keep_bytes =  // of the trajectory record, at the checkpoint
      options.resume ? check_resume(s, staged, options, sys) : 0;
  const std::map<std::string, std::string> provenance = start_provenance(from);
  if (options.resume) check_resume_start(staged, provenance);
  if (from) sys.state.x = from->x;  // at rest (sys.state.v is zero)
  // From here a failure keeps DIR.partial (checkpoint, run.json "failed" with the reason, whatever
  // the exception) for --resume; DIR itself appears only when the run is complete.
  staged.keep_on_failure();
  write_file_atomically(tmp / "scenario.toml", s.text);
  RunManifest manifest;
  manifest.model = "coarse";
  manifest.status = "running";
  manifest.provenance = provenance;
  write_run_manifest(tmp, manifest);
  if (from) fmt::print(report, "start: {} (velocities zero)\n", provenance.at("start_state"));

  RunOutcome res;
  double fire_tolerance = 0;
  StateReport state;
  run_with_failure_status(tmp, manifest, [&] {
    // Ctrl-C / kill: run.json says so (kill -9 cannot be caught: run.json then stays "running").
    RunManifest interrupted = manifest;
    interrupted.message = fmt::format(
        "interrupted by a signal; {} keeps the last checkpoint: run again with --resume",
        tmp.string());
    std::optional<InterruptedRunGuard> interrupt_guard;
    if (options.signal_guard) interrupt_guard.emplace(tmp, interrupted);
    // Trajectory frames go to an append-only record (cut back to the checkpoint on --resume, which
    // must cover it) and become trajectory.h5 (H5MD) when the run is complete.
    TrajectoryRecorder recorder(tmp / "trajectory.record", sys.state.x.size(), keep_bytes);
    const auto lattice = scenario::coarse_lattice(s);
    fmt::print(report, "scenario {}: sheet {}\n", s.name, scenario::describe_lattice(s, lattice));
    const std::vector<std::string> resolution_notes = scenario::coarse_resolution_notes(s, lattice);
    for (const std::string& note : resolution_notes) fmt::print(report, "  note: {}\n", note);

    if (keep_bytes == 0 && options.trajectory_every > 0) record_start_frame(sys, recorder);
    std::int64_t chunks_seen = 0;
    const FrameSink frames = [&](const System& now, const ChunkStatus& status) {
      if (options.trajectory_every > 0 && chunks_seen++ % options.trajectory_every == 0)
        recorder.record(now, status);
    };
    const RunSettings settings = run_settings(options, recorder);
    fire_tolerance = settings.fire_tolerance;
    res = run_to_state(sys, s.source_hash, s.coarse, settings, tmp / "checkpoint.bin",
                       options.resume, frames);

    state = report_state(sys);
    write_final_state(s, sys, state, lattice, res, recorder, tmp, dir);
    const Ending ending = ending_of(res, options, s, fire_tolerance);
    json summary = run_summary(s, sys, state, lattice, res, options, ending, fire_tolerance,
                               resolution_notes, input.coarse.coarsening);
    if (s.coarse.approach_force > 0)  // the lj approach stage: where it ended, how
      summary["approach"] = {{"force_eV_per_A", s.coarse.approach_force},
                             {"ended_at_step", res.approach_steps},
                             {"criterion_met", res.approach_criterion_met}};
    summary["start"] = provenance.empty() ? json{{"start", "flat"}} : json(provenance);
    if (res.integrator == Integrator::fast)
      summary["fast_jumps_limited"] = {{"shortened", res.fast_jumps_shortened},
                                       {"rejected", res.fast_jumps_rejected}};
    write_file_atomically(tmp / "summary.json", summary.dump(2) + "\n");
    manifest.outputs = {{"final_data", "final.data"},
                        {"final_dump", "final.dump"},
                        {"final_vtu", "final.vtu"},
                        {"trajectory_h5md", "trajectory.h5"},
                        {"summary", "summary.json"},
                        {"continue_input", ContinueFiles::input},
                        {"start_data", ContinueFiles::start_data}};
    manifest.status = "complete";
    manifest.message = ending.message;
    write_run_manifest(tmp, manifest);
    std::error_code ec;
    fs::remove(tmp / "checkpoint.bin", ec);
    fs::remove(recorder.file(), ec);
    interrupt_guard.reset();  // its side directory must not move with DIR
    staged.commit();
  });
  print_run_end(report, s, dir, res, state, manifest.message, fire_tolerance);
}

void snapshot_run(const fs::path& run_arg, const fs::path& out, std::int64_t frame,
                  std::ostream& report) {
  std::error_code ec;
  fs::path run = run_arg;
  if (!fs::exists(run / "run.json", ec) &&
      fs::exists(fs::path(run.string() + ".partial") / "run.json", ec))
    run = fs::path(run.string() + ".partial");
  const RunManifest m = read_run_manifest(run);
  const std::string manifest = (run / "run.json").string();
  if (m.model != "coarse")
    throw InputError(manifest, 0, "model", m.model,
                     "not a native coarse run (delam coarse run): it has no trajectory record");
  if (m.status != "running" && m.status != "failed")
    throw InputError(manifest, 0, "status", m.status,
                     m.status == "complete"
                         ? fmt::format("the run is complete: measure its final state with "
                                       "`delam measure {}`",
                                       run.string())
                         : "only an unfinished run (running, failed) has a trajectory record");
  const fs::path scenario_file = run / m.scenario;
  const scenario::Scenario s = coarsened(scenario::read_scenario(scenario_file));
  check_sheet_memory(s);
  System sys = build_flat_sheet(s);
  const fs::path record = run / "trajectory.record";
  if (!fs::exists(record, ec))
    throw Error(
        fmt::format("{}: no trajectory record (the run was started with "
                    "--trajectory-every 0, or has recorded nothing yet)",
                    record.string()));
  StagedDirectory staged(out, ExistingOutput::refuse);
  const std::size_t n = sys.state.x.size();
  // The record has no header: it must be this scenario's. Its first frame is the flat start
  // (when the run recorded it), and the checkpoint names the scenario and how much of the
  // record it covers, in whole frames.
  const RecordFrame first = read_record_frame(record, n, sys.model.timestep, 0);
  // Every coarse run records its flat start first: a record without it cannot be checked.
  // A --from run starts from another run's state: its first frame is that, at step 0.
  const bool from_run = m.provenance.contains("from_run");
  if (first.step != 0 || (first.positions != sys.state.x && !from_run))
    throw Error(fmt::format(
        "{}: its first frame {}: the record does not fit the run's scenario", record.string(),
        first.step != 0 ? fmt::format("is at step {}, not the flat start (step 0) every coarse run "
                                      "records first",
                                      first.step)
                        : fmt::format("is not the flat start of {}", scenario_file.string())));
  // Only the checkpoint names the scenario (its hash): without it a scenario swapped for one of
  // the same lattice would pass the checks above unnoticed.
  if (!fs::exists(run / "checkpoint.bin", ec))
    throw Error(fmt::format(
        "{}: no checkpoint.bin beside it, so it cannot be shown to fit {} (only the checkpoint "
        "names the run's scenario): refused as a record that does not fit the run's scenario "
        "would be; snapshot the run after its first checkpoint (--checkpoint-steps)",
        record.string(), scenario_file.string()));
  std::optional<Checkpoint> ck;
  if (fs::exists(run / "checkpoint.bin", ec)) {
    ck = read_checkpoint(run / "checkpoint.bin");
    if (ck->scenario_hash != s.source_hash || ck->x.size() != n ||
        ck->trajectory_bytes % record_frame_bytes(n) != 0)
      throw Error(fmt::format(
          "{}: the run's checkpoint is of another scenario or sheet ({} particles, {} bytes of "
          "record) than {} ({} particles): the record does not fit the run's scenario",
          record.string(), ck->x.size(), ck->trajectory_bytes, scenario_file.string(), n));
  }
  const RecordFrame f = read_record_frame(record, n, sys.model.timestep, frame);
  sys.state.x = f.positions;
  sys.step = f.step;
  // The record keeps no velocities; the checkpoint has them for its own step.
  const bool velocities = ck && ck->step == f.step && ck->x == f.positions;
  if (velocities) sys.state.v = ck->v;
  const StateReport state = report_state(sys);
  const std::string velocity_note =
      velocities ? fmt::format("velocities from the checkpoint at step {}", ck->step)
                 : fmt::format(
                       "no velocities ({}): forces without the damping force, stress "
                       "without the kinetic term",
                       ck ? fmt::format("the checkpoint is at step {}", ck->step)
                          : std::string("no checkpoint"));
  write_file_atomically(staged.path() / "final.dump", format_state_dump(sys, state));
  write_file_atomically(staged.path() / "scenario.toml", s.text);
  RunManifest snapshot;
  snapshot.model = "coarse";
  snapshot.status = "snapshot";
  snapshot.message = fmt::format(
      "frame {} of {} (step {}, t {:g} ps) of the unfinished run {} (status \"{}\"): not the "
      "protocol's final state; max displacement {:.3g} A in the chunk before it (tolerance {:g}); "
      "{}",
      f.index, f.frames, f.step, f.time_ps, fs::absolute(run).string(), m.status,
      f.max_displacement_A, s.coarse.displacement_tolerance, velocity_note);
  snapshot.outputs = {{"final_dump", "final.dump"}};
  write_run_manifest(staged.path(), snapshot);
  staged.commit();
  fmt::print(report,
             "{}: frame {} of {} (step {}, t {:g} ps): potential {:.10g} eV, max |F| {:.3g} eV/A, "
             "max displacement {:.3g} A per {} steps (tolerance {:g}); {}\n"
             "snapshot written to {}; measure it with: delam measure {}\n",
             record.string(), f.index, f.frames, f.step, f.time_ps, f.potential_eV,
             f.max_force_eV_per_A, f.max_displacement_A, s.coarse.snapshot_interval,
             s.coarse.displacement_tolerance, velocity_note, out.string(), out.string());
}

void export_lammps(const scenario::Scenario& input, const fs::path& dir, std::ostream& report) {
  check_timestep_stability(input);
  const scenario::Scenario s = coarsened(input);  // the deck writes the model's constants
  check_sheet_memory(s);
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
