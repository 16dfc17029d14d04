// `delam measure` and `delam compare` (issue 4): argument parsing only; the work is in
// delam::compare.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "delam/common/error.hpp"
#include "delam/common/output_path.hpp"
#include "delam/compare/report.hpp"
#include "delam/scenario/models.hpp"
#include "options.hpp"

namespace delam::cli {
namespace {

struct MeasureArgs {
  std::string scenario, model, label, sheet_types, pair, out;
  std::int64_t frame = -1;
  double spacing = 5.0, threshold = 2.0, min_ridge = 2.0, profile_step = 0;
  std::optional<double> z_conformed;
  std::vector<std::string> lines;
  int threads = 1;
  bool no_plots = false, quiet = false, allow_incomplete = false;
};

void add_measure_options(CLI::App* cmd, MeasureArgs& a) {
  cmd->add_option("-o,--output", a.out, "output directory (must not exist or be empty)")
      ->required();
  cmd->add_option("--scenario", a.scenario,
                  "scenario TOML (required for raw dump/data files; overrides a run directory's)");
  cmd->add_option("--frame", a.frame, "dump / H5MD frame: 0 = first, -1 = last")
      ->check(integer_in(-1, kMaxStepCount, "(frame index)"));
  cmd->add_option("--model", a.model, "model of a raw file: " + scenario::run_model_ids())
      ->default_str("guessed");
  cmd->add_option("--label", a.label,
                  "name of the run in reports: letters, digits, . _ + - (default: the run's name)");
  cmd->add_flag("--allow-incomplete", a.allow_incomplete,
                "measure a run directory whose run.json says running or failed (noted in every "
                "output)");
  cmd->add_option("--sheet-types", a.sheet_types, "atom types forming the sheet, e.g. 1 or 1,2")
      ->default_str("carbon / type 1");
  // From 0.05 A (finer resolves nothing: the C-C bond is 1.42 A), as a study's [measure].
  cmd->add_option("--grid-spacing", a.spacing, "height-field grid spacing, A")
      ->check(number_in(0.05, 1e4, "A"));
  cmd->add_option("--threshold", a.threshold, "delamination threshold h_thr, A")
      ->check(number_in(0, 1e4, "A", /*exclude_lo=*/true));
  cmd->add_option("--min-ridge-length", a.min_ridge, "drop skeleton spurs shorter than this, nm")
      ->check(number_in(0, 1e6, "nm"));
  cmd->add_option("--z-conformed", a.z_conformed,
                  "use this conformed level (A) instead of measuring it")
      ->check(number_in(-1e4, 1e4, "A"))
      ->default_str("measured");
  cmd->add_option("--pair", a.pair, "particle pair i,j of the parallel/perpendicular profiles")
      ->default_str("0,1");
  cmd->add_option("--line", a.lines, "extra profile x0,y0,x1,y1 (nm); repeatable");
  cmd->add_option("--profile-step", a.profile_step, "profile sampling step, A")
      ->check(number_in(0, 1e4, "A", /*exclude_lo=*/true))
      ->default_str("half the grid spacing");
  cmd->add_option("--threads", a.threads, "threads for parsing dumps")
      ->check(integer_in(1, 1024, "threads"));
  cmd->add_flag("--no-plots", a.no_plots, "do not make PNG figures");
  cmd->add_flag("-q,--quiet", a.quiet, "only the summary");
}

std::vector<double> numbers(const std::string& what, const std::string& text, std::size_t n) {
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = text.substr(start, comma - start);
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw Error(fmt::format("{} = {}: \"{}\" is not a number", what, text, item));
    v.push_back(x);
    start = comma + 1;
  }
  if (v.size() != n)
    throw Error(fmt::format("{} = {}: expected {} comma-separated numbers", what, text, n));
  return v;
}

/// The command line's measure options: the texts of --sheet-types, --pair and --line parsed,
/// the rest as given (compare::measure_options checks the label and model).
compare::MeasureOptions measure_options(const MeasureArgs& a) {
  compare::MeasureRequest r;
  r.scenario = a.scenario;
  r.frame = a.frame;
  r.model = a.model;
  r.label = a.label;
  r.threads = a.threads;
  r.allow_incomplete = a.allow_incomplete;
  if (!a.sheet_types.empty()) {
    std::size_t start = 0;
    while (start <= a.sheet_types.size()) {
      std::size_t comma = a.sheet_types.find(',', start);
      if (comma == std::string::npos) comma = a.sheet_types.size();
      const std::string item = a.sheet_types.substr(start, comma - start);
      if (item.empty() || item.size() > 9 ||
          item.find_first_not_of("0123456789") != std::string::npos)
        throw Error(
            fmt::format("--sheet-types = {}: \"{}\" is not an atom type", a.sheet_types, item));
      r.sheet_types.push_back(std::stoi(item));
      start = comma + 1;
    }
  }
  r.grid_spacing = a.spacing;
  r.threshold = a.threshold;
  r.min_ridge_length = a.min_ridge;
  r.z_conformed = a.z_conformed;
  if (!a.pair.empty()) {
    const auto v = numbers("--pair", a.pair, 2);
    r.pair = std::pair<int, int>{static_cast<int>(v[0]), static_cast<int>(v[1])};
  }
  for (const std::string& l : a.lines) {
    const auto v = numbers("--line", l, 4);
    r.lines.push_back({v[0], v[1], v[2], v[3]});
  }
  r.profile_step = a.profile_step;
  r.plots = !a.no_plots;
  r.quiet = a.quiet;
  return compare::measure_options(r, "--");
}

}  // namespace

void add_compare_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand("measure",
                                   "Height field, profiles, wrinkle metrics and stress of one run");
    auto args = std::make_shared<MeasureArgs>();
    auto run = std::make_shared<std::string>();
    cmd->add_option(
           "RUN", *run,
           "a delam run directory (run.json), or a LAMMPS dump / data file / delam H5MD file")
        ->required();
    add_measure_options(cmd, *args);
    cmd->callback([args, run] {
      const auto out = normalize_output_path(args->out, OutputKind::new_directory,
                                             {{"RUN", *run}, {"--scenario", args->scenario}});
      compare::run_measure(*run, out, measure_options(*args), std::cout);
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "compare",
        "Aligned comparison of runs of one scenario: differences, scores, pass/fail "
        "(exit status 2 when a tolerance fails)");
    auto args = std::make_shared<MeasureArgs>();
    auto runs = std::make_shared<std::vector<std::string>>();
    auto tolerances = std::make_shared<std::string>();
    auto overrides = std::make_shared<std::vector<std::string>>();
    auto reg = std::make_shared<compare::RegistrationOptions>();
    auto do_register = std::make_shared<bool>(false);
    auto shift_nm = std::make_shared<double>(5.0);
    cmd->add_option("RUNS", *runs, "two or more runs (the first is the reference)")
        ->required()
        ->expected(2, -1);
    add_measure_options(cmd, *args);
    cmd->add_option("--tolerances", *tolerances,
                    "tolerance file (TOML, format delam-tolerances v1)");
    cmd->add_option("--tol", *overrides,
                    "override one tolerance, table.key=value (e.g. height.rmse_A=1.5); repeatable");
    cmd->add_flag("--register", *do_register,
                  "register every run onto the first (translation + small rotation)");
    cmd->add_option("--max-shift", *shift_nm,
                    "registration search range, nm (at most the reference field's extent)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-rotation", reg->max_rotation_deg,
                    "registration search range, degrees (at most 180)")
        ->check(CLI::NonNegativeNumber);
    cmd->callback([=] {
      compare::CompareOptions o;
      o.measure = measure_options(*args);
      o.tolerances = *tolerances;
      o.overrides = *overrides;
      o.register_runs = *do_register;
      o.registration = *reg;
      o.registration.max_shift_A = *shift_nm * scenario::kAngstromPerNm;
      std::vector<std::filesystem::path> paths(runs->begin(), runs->end());
      std::vector<NamedInput> inputs{{"--scenario", args->scenario}, {"--tolerances", *tolerances}};
      for (const auto& p : paths) inputs.push_back({"RUN", p});
      const auto out = normalize_output_path(args->out, OutputKind::new_directory, inputs);
      const compare::CompareResult r = compare::run_compare(paths, out, o, std::cout);
      if (!r.pass) throw CLI::RuntimeError(2);
    });
  }
}

}  // namespace delam::cli
