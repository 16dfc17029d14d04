#include <fmt/format.h>

#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "delam/atomistic/commands.hpp"
#include "delam/common/error.hpp"
#include "delam/common/output_path.hpp"
#include "delam/common/slurm_syntax.hpp"
#include "options.hpp"

namespace delam::cli {

void add_atomistic_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand("atomistic",
                                 "LAMMPS atomistic setups: AIREBO graphene on model A (LJ wall) "
                                 "or model B (frozen Si, Tersoff) (paper, Appendix C)");
  cmd->require_subcommand(1);

  struct Args {
    std::string scenario, out, dir, potentials, emit;
    atomistic::RunOptions run;
    atomistic::SlurmOptions slurm;
    std::vector<std::string> vars;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();

  auto* gen = cmd->add_subcommand(
      "generate", "Write the complete LAMMPS setup of a scenario into a run directory");
  gen->add_option("SCENARIO", args->scenario,
                  "scenario TOML file ([atomistic] table: model, protocol, ...)")
      ->required();
  gen->add_option("-o,--output", args->out, "run directory to create (must not exist or be empty)")
      ->required();
  gen->add_option("--potentials", args->potentials, "directory with CH.airebo and SiC.tersoff")
      ->default_str("$LAMMPS_POTENTIALS, else /usr/share/lammps/potentials");
  gen->callback([args] {
    const auto out =
        normalize_output_path(args->out, OutputKind::new_directory,
                              {{"SCENARIO", args->scenario}, {"--potentials", args->potentials}});
    atomistic::GenerateOptions opt;
    opt.potentials = args->potentials;
    atomistic::generate(load_scenario(args->scenario), out, opt, std::cout);
  });

  auto* run = cmd->add_subcommand(
      "run", "Run a generated deck with LAMMPS (or --emit slurm: write an sbatch script)");
  run->add_option("DIR", args->dir, "run directory written by `delam atomistic generate`")
      ->required();
  run->add_option("--np", args->run.np, "MPI ranks (> 1: mpirun -np N lmp ...)")
      ->check(integer_in(1, kMaxRanks, "ranks"));
  run->add_option("--lmp", args->run.lmp, "LAMMPS executable (a name on PATH, or a path)");
  run->add_option("--mpirun", args->run.mpirun,
                  "MPI launcher for --np > 1 (a name on PATH, or a path)");
  run->add_option("--var", args->vars, "override a deck variable: --var NAME VALUE (repeatable)")
      ->expected(2)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run->add_flag("-q,--quiet", args->run.quiet, "no progress lines");
  run->add_flag("--force", args->run.force,
                "run again although the directory is complete (replaces its results)");
  run->add_option("--emit", args->emit, "write a batch script instead of running: slurm")
      ->check(one_of({"slurm"}))
      ->default_str("none: run now");
  run->add_option("--nodes", args->slurm.nodes, "--emit slurm: nodes")
      ->check(integer_in(1, 100000, "nodes"));
  run->add_option("--ntasks", args->slurm.ntasks, "--emit slurm: MPI tasks in all")
      ->check(integer_in(1, 10000000, "tasks"));
  run->add_option("--time", args->slurm.time, "--emit slurm: wall-time limit (sbatch --time)");
  run->add_option("--partition", args->slurm.partition, "--emit slurm: partition");
  run->add_option("--account", args->slurm.account, "--emit slurm: account");
  run->add_option("--launcher", args->slurm.launcher, "--emit slurm: srun or mpirun")
      ->check(one_of({"srun", "mpirun"}));
  run->add_option("--module", args->slurm.modules,
                  "--emit slurm: `module load` this first (repeatable)");
  run->callback([args, run] {
    if (args->emit == "slurm") {
      if (run->count("--lmp")) args->slurm.lmp = args->run.lmp;
      try {
        atomistic::emit_slurm(args->dir, args->slurm, std::cout);
      } catch (const SlurmValueError& e) {
        // A value that cannot go into the script: a usage error (exit 2).
        std::fprintf(stderr, "delam: error: %s\n", e.what());
        throw CLI::RuntimeError(kUsageExit);
      }
      return;
    }
    for (const char* opt :
         {"--nodes", "--ntasks", "--time", "--partition", "--account", "--launcher", "--module"})
      if (run->count(opt)) throw Error(fmt::format("{} applies to --emit slurm only", opt));
    for (std::size_t i = 0; i + 1 < args->vars.size(); i += 2)
      args->run.vars.emplace_back(args->vars[i], args->vars[i + 1]);
    atomistic::run(args->dir, args->run, std::cout);
  });
}

}  // namespace delam::cli
