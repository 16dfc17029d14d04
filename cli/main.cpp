// delam: thin command-line front end; every subcommand's work lives in the libraries.
#include <fmt/format.h>

#include <cstdio>

#include "commands.hpp"
#include "delam/common/error.hpp"
#include "options.hpp"

int main(int argc, char** argv) {
  CLI::App app{"delam: cross-validate a coarse-grained graphene sheet model against LAMMPS"};
  app.require_subcommand(1);
  app.set_version_flag(
      "--version", [] { return delam::cli::version_text(); },
      "print the version, the git revision and the LAMMPS executable found");
  // --help shows every option's default (options without one say so in their text).
  app.option_defaults()->always_capture_default();
  app.formatter(std::make_shared<delam::cli::HelpFormatter>());
  // Usage errors: one line "delam: error: ...", exit status 2 (subcommands inherit this).
  app.failure_message(delam::cli::usage_error_message);
  delam::cli::add_scenario_commands(app);
  delam::cli::add_coarse_commands(app);
  delam::cli::add_scalar_commands(app);
  delam::cli::add_compare_commands(app);
  delam::cli::add_atomistic_commands(app);
  delam::cli::add_fvk_commands(app);
  delam::cli::add_properties_commands(app);
  delam::cli::add_study_commands(app, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help / version / the usage error
    return code == 0 || e.get_name() == "RuntimeError" ? code : delam::cli::kUsageExit;
  } catch (...) {
    // delam::Error (bad input, a failed run), std::bad_alloc, anything: one line, exit 1.
    std::fprintf(stderr, "delam: error: %s\n",
                 delam::failure_reason(std::current_exception()).c_str());
    return 1;
  }
  return 0;
}
