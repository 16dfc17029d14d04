#pragma once
// Each component registers its subcommands on the CLI11 app; the callbacks call library code.
#include <CLI/CLI.hpp>

#include "delam/scenario/scenario.hpp"

namespace delam::cli {

void add_coarse_commands(CLI::App& app);
void add_scalar_commands(CLI::App& app);
void add_compare_commands(CLI::App& app);
void add_atomistic_commands(CLI::App& app);
void add_scenario_commands(CLI::App& app);
void add_fvk_commands(CLI::App& app);
void add_properties_commands(CLI::App& app);
/// `study`, `report`, `validate`; argv is recorded in study manifests.
void add_study_commands(CLI::App& app, int argc, char** argv);

/// Read the scenario at `path`, or the built-in default when `path` is empty.
scenario::Scenario load_scenario(const std::string& path);

/// "runs/<name>-YYYYmmdd-HHMMSS": a fresh output directory when -o is not given.
std::string default_run_dir(const std::string& name);

}  // namespace delam::cli
