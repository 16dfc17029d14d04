#include <fmt/format.h>

#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "delam/common/error.hpp"
#include "delam/properties/properties.hpp"

namespace delam::cli {
namespace {

std::vector<std::string> split_models(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string m; std::getline(in, m, ',');)
    if (!m.empty()) out.push_back(m);
  return out;
}

}  // namespace

void add_properties_commands(CLI::App& app) {
  struct Args {
    std::string scenario, out, target, from;
    std::string models = fmt::format("{}", fmt::join(properties::known_models(), ","));
    std::string lmp = "lmp";
    bool no_plots = false, quiet = false;
  };
  auto args = std::make_shared<Args>();

  auto* prop = app.add_subcommand(
      "properties",
      "Material properties of every model by the same virtual experiments (E2D, Poisson, kappa, "
      "adhesion curve, derived lengths)");
  prop->add_option("SCENARIO", args->scenario, "scenario TOML file")->required();
  prop->add_option("-o,--output", args->out, "output directory (must not exist or be empty)")
      ->required();
  prop->add_option("--models", args->models,
                   fmt::format("comma-separated: {} (default: all)",
                               fmt::join(properties::known_models(), ", ")));
  prop->add_option("--lmp", args->lmp, "LAMMPS executable (default lmp)");
  prop->add_flag("--no-plots", args->no_plots, "skip the PNG figures");
  prop->add_flag("-q,--quiet", args->quiet, "no progress lines");
  prop->callback([args] {
    properties::PropertiesOptions o;
    o.models = split_models(args->models);
    o.experiments.lmp = args->lmp;
    o.plots = !args->no_plots;
    o.quiet = args->quiet;
    properties::run_properties(load_scenario(args->scenario), args->out, o, std::cout);
  });

  auto* cal = app.add_subcommand(
      "calibrate",
      "Write the [coarse] k_stretch, k_bend and lj adhesion that match the CG's E2D, kappa and "
      "work of adhesion to model A or B");
  cal->add_option("SCENARIO", args->scenario, "scenario TOML file")->required();
  cal->add_option("--to", args->target, "target model: A or B")
      ->required()
      ->check(CLI::IsMember({"A", "B"}));
  cal->add_option("-o,--output", args->out, "the calibrated scenario TOML (must not exist)")
      ->required();
  cal->add_option("--properties", args->from,
                  "take the target's values from this properties.json instead of measuring");
  cal->add_option("--lmp", args->lmp, "LAMMPS executable (default lmp)");
  cal->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cal->callback([args] {
    properties::PropertiesOptions o;
    o.experiments.lmp = args->lmp;
    o.quiet = args->quiet;
    std::optional<std::filesystem::path> from;
    if (!args->from.empty()) from = args->from;
    properties::calibrate(load_scenario(args->scenario), args->target, args->out, from, o,
                          std::cout);
  });
}

}  // namespace delam::cli
