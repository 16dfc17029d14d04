#include <algorithm>
#include <iostream>
#include <map>
#include <thread>

#include "commands.hpp"
#include "delam/coarse/commands.hpp"
#include "delam/common/output_path.hpp"
#include "options.hpp"

namespace delam::cli {

void add_coarse_commands(CLI::App& app) {
  auto* coarse =
      app.add_subcommand("coarse", "The native coarse-grained model (paper, Appendix A)");
  coarse->require_subcommand(1);

  struct Args {
    std::string scenario, data, out;
    std::int64_t steps = -1;
    bool quiet = false;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::string integrator = "damped";
    bool resume = false;
    std::int64_t checkpoint_steps = 0;
    double checkpoint_minutes = 5.0;
    double fire_tolerance = 1e-6;
    std::int64_t trajectory_every = 1;
    std::string run_dir;
    std::int64_t frame = -1;
    std::string from;
  };
  auto args = std::make_shared<Args>();

  auto* eval = coarse->add_subcommand(
      "eval", "Evaluate the model on a LAMMPS data file (like LAMMPS `run 0`)");
  eval->add_option("SCENARIO", args->scenario, "scenario TOML file")->required();
  eval->add_option("--data", args->data,
                   "LAMMPS data file (atom_style molecular, Bonds, Impropers)")
      ->required();
  eval->add_option("-o,--output", args->out,
                   "output LAMMPS text dump (replaced if it exists; never one of the inputs)")
      ->required();
  eval->callback([args] {
    const auto out = normalize_output_path(args->out, OutputKind::file,
                                           {{"SCENARIO", args->scenario}, {"--data", args->data}});
    coarse::eval_data_file(load_scenario(args->scenario), args->data, out, std::cout);
  });

  auto* run = coarse->add_subcommand("run", "Damped dynamics from the flat start (paper protocol)");
  run->add_option("SCENARIO", args->scenario, "scenario TOML file")
      ->default_str("the built-in two-particle scenario");
  run->add_option(
         "-o,--output", args->out,
         "output directory (must not exist or be empty; built as DIR.partial until complete)")
      ->default_str("runs/<scenario>-<date>-<time>");
  run->add_option("--steps", args->steps,
                  "run exactly this many timesteps (fire: iterations) instead of the stop "
                  "criterion")
      ->check(integer_in(0, kMaxStepCount, "steps"))
      ->default_str("none: the criterion");
  run->add_flag("-q,--quiet", args->quiet, "no progress lines");
  run->add_option("--integrator", args->integrator,
                  "damped: the paper's protocol; fast: the same state sooner; fire: nearest "
                  "low-energy equilibrium")
      ->check(one_of({"damped", "fast", "fire"}))
      ->type_name("damped|fast|fire");
  run->add_flag("--resume", args->resume,
                "continue an interrupted run from DIR.partial/checkpoint.bin");
  run->add_option("--checkpoint-steps", args->checkpoint_steps,
                  "checkpoint every N timesteps, at criterion chunk ends (0: by time only)")
      ->check(integer_in(0, kMaxStepCount, "steps"));
  run->add_option("--checkpoint-minutes", args->checkpoint_minutes,
                  "checkpoint every M minutes of wall time (0: by steps only)")
      ->check(number_in(0, 1e6, "minutes"));
  run->add_option("--fire-tolerance", args->fire_tolerance,
                  "fire: stop when max |F| is below this, eV/A")
      ->check(number_in(0, 1e3, "eV/A", /*exclude_lo=*/true));
  run->add_option("--trajectory-every", args->trajectory_every,
                  "record every k-th criterion chunk in trajectory.h5 (0: final state only)")
      ->check(integer_in(0, kMaxStepCount, "chunks"));
  run->add_option("--from", args->from,
                  "start from the final state of the complete coarse run RUN (its positions "
                  "interpolated onto this scenario's lattice; velocities zero)")
      ->type_name("RUN");
  run->add_option("--threads", args->threads,
                  "threads of the force kernel (results do not depend on it)")
      ->check(integer_in(1, kMaxThreads, "threads"))
      ->default_str("all cores");
  run->callback([args, run] {
    // The output path is settled (or refused) before the scenario is even read.
    std::filesystem::path out;
    if (run->count("--output"))
      out = normalize_output_path(
          args->out, args->resume ? OutputKind::resumable_directory : OutputKind::new_directory,
          {{"SCENARIO", args->scenario}});
    coarse::RunOptions opt;
    if (args->steps >= 0) opt.run.steps = args->steps;
    opt.run.quiet = args->quiet;
    opt.run.threads = args->threads;
    static const std::map<std::string, coarse::Integrator> integrators{
        {"damped", coarse::Integrator::damped},
        {"fast", coarse::Integrator::fast},
        {"fire", coarse::Integrator::fire}};
    opt.run.integrator = integrators.at(args->integrator);
    opt.resume = args->resume;
    opt.run.checkpoint_steps = args->checkpoint_steps;
    opt.run.checkpoint_minutes = args->checkpoint_minutes;
    opt.run.fire_tolerance = args->fire_tolerance;
    opt.trajectory_every = args->trajectory_every;
    opt.from = args->from;
    const auto s = load_scenario(args->scenario);
    coarse::run_scenario(s, out.empty() ? std::filesystem::path(default_run_dir(s.name)) : out, opt,
                         std::cout);
  });

  auto* snap = coarse->add_subcommand(
      "snapshot", "One recorded frame of an unfinished run as a run directory to measure");
  snap->add_option("RUN", args->run_dir,
                   "the unfinished run: DIR.partial (or DIR, when only DIR.partial exists)")
      ->required();
  snap->add_option("-o,--output", args->out, "output directory (must not exist or be empty)")
      ->required();
  snap->add_option("--frame", args->frame,
                   "0 = the first recorded frame, -1 = the last complete one (default; "
                   "negative counts back)");
  snap->callback([args] {
    const auto out =
        normalize_output_path(args->out, OutputKind::new_directory, {{"RUN", args->run_dir}});
    coarse::snapshot_run(args->run_dir, out, args->frame, std::cout);
  });

  auto* exp = coarse->add_subcommand("export-lammps",
                                     "Write the model as a LAMMPS deck (data file + input)");
  exp->add_option("SCENARIO", args->scenario, "scenario TOML file")->required();
  exp->add_option("-o,--output", args->out, "output directory (must not exist or be empty)")
      ->required();
  exp->callback([args] {
    const auto out =
        normalize_output_path(args->out, OutputKind::new_directory, {{"SCENARIO", args->scenario}});
    coarse::export_lammps(load_scenario(args->scenario), out, std::cout);
  });
}

}  // namespace delam::cli
