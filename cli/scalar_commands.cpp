#include <iostream>

#include "commands.hpp"
#include "delam/common/error.hpp"
#include "delam/scalar/commands.hpp"

namespace delam::cli {

void add_scalar_commands(CLI::App& app) {
  auto* scalar =
      app.add_subcommand("scalar", "The scalar height-field (\"fuse\") model (paper, Appendix B)");
  scalar->require_subcommand(1);
  struct Args {
    std::string scenario, out;
    bool quiet = false, resume = false;
  };
  auto args = std::make_shared<Args>();
  auto* run = scalar->add_subcommand(
      "run", "Solve B grad^4 z - E grad^2 z + f(z - s) = 0 with attachment updates");
  run->add_option("SCENARIO", args->scenario,
                  "scenario TOML file (default: the built-in two-particle scenario)");
  run->add_option(
      "-o,--output", args->out,
      "output directory (must not exist or be empty; default runs/<scenario>-<date>-<time>)");
  run->add_flag("-q,--quiet", args->quiet, "no progress lines");
  run->add_flag("--resume", args->resume,
                "continue the interrupted run in OUTPUT.partial from its last checkpoint (the same "
                "scenario file is required)");
  run->callback([args] {
    if (args->resume && args->out.empty())
      throw Error("--resume needs -o OUTPUT: the directory of the interrupted run");
    const scenario::Scenario s = load_scenario(args->scenario);
    scalar::RunOptions opt;
    opt.quiet = args->quiet;
    opt.resume = args->resume;
    scalar::run_scenario(s, args->out.empty() ? default_run_dir(s.name) : args->out, opt,
                         std::cout);
  });
}

}  // namespace delam::cli
