#include <fmt/format.h>

#include <ctime>

#include "commands.hpp"
#include "delam/coarse/constants.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::cli {

scenario::Scenario load_scenario(const std::string& path) {
  if (path.empty())
    return scenario::parse_scenario(scenario::builtin_two_particles_toml(),
                                    "<built-in two-particles>");
  return scenario::read_scenario(path);
}

std::string default_run_dir(const std::string& name) {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  return fmt::format("runs/{}-{}", name, stamp);
}

void add_scenario_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand("scenario", "Inspect scenario files");
  cmd->require_subcommand(1);
  auto* check =
      cmd->add_subcommand("check", "Validate a scenario and print its lattice and particles");
  auto file = std::make_shared<std::string>();
  check->add_option("SCENARIO", *file, "scenario TOML file")->required();
  check->callback([file] {
    const auto s = load_scenario(*file);
    const auto lat = scenario::coarse_lattice(s);
    fmt::print(
        "{}: scenario \"{}\" (schema {})\n  sheet: {}, {} layer(s)\n  particles: {}\n  nuclei: "
        "{}\n",
        s.source.string(), s.name, s.schema, scenario::describe_lattice(s, lat), s.sheet.layers,
        s.particles.size(), s.nuclei.size());
    for (const std::string& note : scenario::coarse_resolution_notes(s, lat))
      fmt::print("  note: {}\n", note);
    for (const std::string& line : coarse::describe_coarse_model(s)) fmt::print("  {}\n", line);
  });
  auto* show = cmd->add_subcommand("builtin", "Print the built-in default scenario (TOML)");
  show->callback([] { fmt::print("{}", scenario::builtin_two_particles_toml()); });
}

}  // namespace delam::cli
