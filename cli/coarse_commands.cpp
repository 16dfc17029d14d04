#include <algorithm>
#include <iostream>
#include <map>
#include <thread>

#include "commands.hpp"
#include "delam/coarse/commands.hpp"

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
    coarse::Integrator integrator = coarse::Integrator::damped;
    bool resume = false;
    std::int64_t checkpoint_steps = 0;
    double checkpoint_minutes = 5.0;
    double fire_tolerance = 0;
    std::int64_t trajectory_every = 1;
  };
  auto args = std::make_shared<Args>();

  auto* eval = coarse->add_subcommand(
      "eval", "Evaluate the model on a LAMMPS data file (like LAMMPS `run 0`)");
  eval->add_option("SCENARIO", args->scenario, "scenario TOML file")->required();
  eval->add_option("--data", args->data,
                   "LAMMPS data file (atom_style molecular, Bonds, Impropers)")
      ->required();
  eval->add_option("-o,--output", args->out, "output LAMMPS text dump")->required();
  eval->callback([args] {
    coarse::eval_data_file(load_scenario(args->scenario), args->data, args->out, std::cout);
  });

  auto* run = coarse->add_subcommand("run", "Damped dynamics from the flat start (paper protocol)");
  run->add_option("SCENARIO", args->scenario,
                  "scenario TOML file (default: the built-in two-particle scenario)");
  run->add_option(
      "-o,--output", args->out,
      "output directory (must not exist or be empty; default runs/<scenario>-<date>-<time>)");
  run->add_option("--steps", args->steps,
                  "run exactly this many steps instead of the stop criterion")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("-q,--quiet", args->quiet, "no progress lines");
  run->add_option("--integrator", args->integrator,
                  "damped: the paper's protocol; fast: the same state sooner; fire: nearest "
                  "low-energy equilibrium")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, coarse::Integrator>{{"damped", coarse::Integrator::damped},
                                                    {"fast", coarse::Integrator::fast},
                                                    {"fire", coarse::Integrator::fire}}));
  run->add_flag("--resume", args->resume,
                "continue an interrupted run from DIR.partial/checkpoint.bin");
  run->add_option("--checkpoint-steps", args->checkpoint_steps,
                  "checkpoint every N steps (at criterion chunk ends)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--checkpoint-minutes", args->checkpoint_minutes,
                  "checkpoint every M minutes (default 5; 0: off)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--fire-tolerance", args->fire_tolerance,
                  "FIRE stops when max |F| is below this, eV/A (default 1e-6)")
      ->check(CLI::PositiveNumber);
  run->add_option(
         "--trajectory-every", args->trajectory_every,
         "record every k-th criterion chunk in trajectory.h5 (default 1; 0: final state only)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--threads", args->threads,
                  "threads for the force kernel (default: all cores; results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  run->callback([args] {
    coarse::RunOptions opt;
    if (args->steps >= 0) opt.steps = args->steps;
    opt.quiet = args->quiet;
    opt.threads = args->threads;
    opt.integrator = args->integrator;
    opt.resume = args->resume;
    opt.checkpoint_steps = args->checkpoint_steps;
    opt.checkpoint_minutes = args->checkpoint_minutes;
    opt.fire_tolerance = args->fire_tolerance;
    opt.trajectory_every = args->trajectory_every;
    const auto s = load_scenario(args->scenario);
    coarse::run_scenario(s, args->out.empty() ? default_run_dir(s.name) : args->out, opt,
                         std::cout);
  });

  auto* exp = coarse->add_subcommand("export-lammps",
                                     "Write the model as a LAMMPS deck (data file + input)");
  exp->add_option("SCENARIO", args->scenario, "scenario TOML file")->required();
  exp->add_option("-o,--output", args->out, "output directory (must not exist or be empty)")
      ->required();
  exp->callback(
      [args] { coarse::export_lammps(load_scenario(args->scenario), args->out, std::cout); });
}

}  // namespace delam::cli
