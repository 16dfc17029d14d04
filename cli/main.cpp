// delam: thin command-line front end; every subcommand's work lives in the libraries.
#include <fmt/format.h>

#include <cstdio>

#include "commands.hpp"
#include "delam/common/error.hpp"
#include "delam/common/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"delam: cross-validate a coarse-grained graphene sheet model against LAMMPS"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(delam::version()));
  delam::cli::add_scenario_commands(app);
  delam::cli::add_coarse_commands(app);
  delam::cli::add_compare_commands(app);
  delam::cli::add_atomistic_commands(app);
  delam::cli::add_study_commands(app, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const delam::Error& e) {
    std::fprintf(stderr, "delam: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delam: error: %s\n", delam::one_line(e.what()).c_str());
    return 1;
  }
  return 0;
}
