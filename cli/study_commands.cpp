// `delam study ...`, `delam report`, `delam validate`: argument parsing only; the work is in
// delam::study.
#include <fmt/format.h>

#include <cstdio>
#include <ctime>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "delam/common/error.hpp"
#include "delam/common/output_path.hpp"
#include "delam/study/manifest.hpp"
#include "delam/study/report.hpp"
#include "delam/study/runner.hpp"
#include "delam/study/slurm.hpp"
#include "options.hpp"

namespace delam::cli {
namespace {

struct StudyArgs {
  std::string study, out, junit;
  study::RunOptions run;
  bool no_plots = false;
};

void add_run_options(CLI::App* cmd, StudyArgs& a) {
  // The bounds every command shares (options.hpp): "--jobs = 0: ..." in one short line, exit 2.
  cmd->add_option("--jobs", a.run.jobs, "steps running at once (default: the number of cores)")
      ->check(integer_in(1, kMaxJobs, "steps"));
  cmd->add_option("--cores", a.run.cores, "cores the steps share (default: all of this machine's)")
      ->check(integer_in(1, kMaxCores, "cores"));
  cmd->add_option("--np", a.run.np, "MPI ranks of every LAMMPS run (default 1)")
      ->check(integer_in(1, kMaxRanks, "ranks"));
  cmd->add_option("--threads", a.run.threads, "threads of every native CG run (default 1)")
      ->check(integer_in(1, kMaxThreads, "threads"));
  cmd->add_flag("--resume", a.run.resume,
                "continue an interrupted study in DIR: rerun only what had not completed");
  cmd->add_option("--lmp", a.run.lmp, "LAMMPS executable (default: lmp on PATH)");
  cmd->add_option("--mpirun", a.run.mpirun, "MPI launcher for --np > 1 (default: mpirun)");
  cmd->add_flag("-q,--quiet", a.run.quiet, "no progress lines");
}

std::vector<std::string> command_line(int argc, char** argv) {
  std::vector<std::string> v;
  for (int i = 0; i < argc; ++i) v.emplace_back(argv[i]);
  return v;
}

std::string stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char s[32];
  std::strftime(s, sizeof s, "%Y%m%d-%H%M%S", &local);
  return s;
}

/// `delam study run STUDY -o DIR`: every case and comparison of a study into DIR.
void add_run_command(CLI::App* study, const std::vector<std::string>& cmdline) {
  auto* run = study->add_subcommand(
      "run", "Run every case and comparison of a study into DIR (manifest.json)");
  auto a = std::make_shared<StudyArgs>();
  auto cases = std::make_shared<std::vector<std::string>>();
  run->add_option("STUDY", a->study, "study TOML file")->required();
  run->add_option("-o,--output", a->out,
                  "study directory (must not exist or be empty, unless --resume)")
      ->required();
  add_run_options(run, *a);
  run->add_option("--case", *cases, "run only this case's steps (repeatable; Slurm array tasks)");
  run->add_flag("--comparisons-only", a->run.comparisons_only,
                "run only the comparisons (Slurm collect task)");
  run->add_flag("--plan-only", a->run.plan_only, "write DIR and its manifest, run nothing");
  run->callback([a, cases, cmdline] {
    a->run.command_line = cmdline;
    a->run.only_cases = *cases;
    const study::Study st = study::read_study(a->study);
    study::run_study(st, a->out, a->run, std::cerr);
  });
}

/// Prints what `delam study check FILE` says of a valid study: its name, schema, size, cases
/// (models and axis settings) and comparisons.
void print_study_check(const std::string& file) {
  const study::Study st = study::read_study(file);
  fmt::print("{}: study \"{}\" (schema {}, size {}{}): {} case(s), {} comparison(s)\n", file,
             st.name, st.schema, st.size, st.cluster_sized ? ", cluster-sized" : "",
             st.cases.size(), st.comparisons.size());
  for (const study::Case& c : st.cases) {
    std::string axes;
    for (const auto& s : c.axes) axes += fmt::format(" {} = {};", s.key, s.value);
    fmt::print("  case {}: models {};{}\n", c.name, fmt::join(c.models, ", "), axes);
  }
  for (const study::Comparison& c : st.comparisons)
    fmt::print("  comparison {}: {} vs {} ({}{})\n", c.id, c.reference.id(), c.other.id(),
               c.required ? "required" : "not required: ", c.reason);
}

/// `delam study check STUDY`: print_study_check.
void add_check_command(CLI::App* study) {
  auto* check = study->add_subcommand("check", "Validate a study; list its cases and comparisons");
  auto file = std::make_shared<std::string>();
  check->add_option("STUDY", *file, "study TOML file")->required();
  check->callback([file] { print_study_check(*file); });
}

/// Prints the state of study directory `dir`: each case's status (and its last Slurm task's
/// state) and each comparison's verdict; with `array_indices`, only the comma-separated
/// indices of the cases that are not complete (for sbatch --array).
void print_study_status(const std::string& dir, bool array_indices) {
  const auto m = study::read_study_manifest(std::filesystem::path(dir) / "manifest.json");
  std::vector<std::string> missing;
  // The scheduler's state of each case's last Slurm task (empty when never submitted).
  const std::vector<std::string> sched = array_indices
                                             ? std::vector<std::string>(m["cases"].size())
                                             : study::scheduler_states(dir, m["cases"].size());
  std::size_t k = 0;
  for (const auto& c : m["cases"]) {
    if (c["status"] != "complete") missing.push_back(std::to_string(k));
    if (!array_indices)
      fmt::print("case {}: {}{}\n", c["name"].get<std::string>(), c["status"].get<std::string>(),
                 k < sched.size() && !sched[k].empty() ? "; slurm: " + sched[k] : "");
    ++k;
  }
  if (array_indices) {
    fmt::print("{}\n", fmt::join(missing, ","));
    return;
  }
  for (const auto& c : m["comparisons"])
    fmt::print("comparison {}: {}\n", c["id"].get<std::string>(),
               c["verdict"].is_string() ? c["verdict"].get<std::string>() : "NOT RUN");
}

/// `delam study status DIR [--array-indices]`: print_study_status.
void add_status_command(CLI::App* study) {
  auto* status = study->add_subcommand("status", "Print the state of a study directory");
  auto dir = std::make_shared<std::string>();
  auto indices = std::make_shared<bool>(false);
  status->add_option("DIR", *dir, "study directory")->required();
  status->add_flag("--array-indices", *indices,
                   "print only the comma-separated indices of the cases that are not complete "
                   "(Slurm --array)");
  status->callback([dir, indices] { print_study_status(*dir, *indices); });
}

/// What `delam study emit-slurm` reads besides study::SlurmOptions: the study file, the output
/// directory, and the options that are checked before they go into it.
struct EmitSlurmArgs {
  std::string file, out, study_dir, delam;
  std::vector<std::string> time_for;  ///< MODEL=TIME
  study::SlurmOptions o;
};

/// The option values of `emit` that go into SlurmOptions as given, unchecked here: the ranges
/// are checked by check_slurm_options (one message format for every value).
void add_slurm_options(CLI::App* emit, EmitSlurmArgs& a) {
  study::SlurmOptions& o = a.o;
  emit->add_option("--partition", o.partition, "sbatch --partition (a name or a list)");
  emit->add_option("--account", o.account, "sbatch --account");
  emit->add_option("--qos", o.qos, "sbatch --qos");
  emit->add_option("--time", o.time, "sbatch --time of every case task (default 24:00:00)");
  emit->add_option("--time-for", a.time_for,
                   "MODEL=TIME: the time limit of the cases that run MODEL (repeatable; a case "
                   "gets the longest of its models')");
  emit->add_option("--collect-time", o.collect_time,
                   "sbatch --time of the collect task (default 02:00:00)");
  emit->add_option("--mem", o.mem, "sbatch --mem of every case task, e.g. 4G (default: none)");
  emit->add_option("--np", o.np, "MPI ranks per LAMMPS run (the array task's --ntasks)");
  emit->add_option("--threads", o.threads, "threads per native CG run (--cpus-per-task)");
  emit->add_option("--module", o.modules, "`module load NAME` before each task (repeatable)");
  emit->add_option("--env-file", o.env_file, "a file each task sources before delam runs");
  emit->add_option(
      "--mpirun", o.mpirun,
      "MPI launcher inside the allocation, called as LAUNCHER -np $SLURM_NTASKS (default "
      "mpirun)");
  emit->add_option("--lmp", o.lmp, "the LAMMPS executable on the cluster (default lmp)");
  emit->add_option("--study-dir", a.study_dir, "where the study writes (default: DIR/study)");
  emit->add_option("--delam", a.delam, "the delam binary on the cluster (default: this one)");
}

/// Writes the batch scripts of `emit`'s arguments. A value that cannot go into a batch script
/// (given as "", a malformed --time-for, or refused by check_slurm_options) is a usage error:
/// one "delam: error:" line and exit 2.
void emit_slurm_scripts(const CLI::App* emit, EmitSlurmArgs& a) {
  a.o.study_dir = a.study_dir;
  a.o.delam = a.delam;
  try {
    // An option given as "" is refused, not taken as "not given".
    for (const char* key : {"--partition", "--account", "--qos", "--mem", "--env-file",
                            "--study-dir", "--delam", "--lmp", "--mpirun"})
      if (emit->get_option(key)->count() > 0 && emit->get_option(key)->as<std::string>().empty())
        throw study::SlurmOptionError(key, "", "empty (leave the option out instead)");
    for (const std::string& kv : a.time_for) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        throw study::SlurmOptionError("--time-for", kv, "expected MODEL=TIME, e.g. A=48:00:00");
      a.o.model_time[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    const study::Study st = study::read_study(a.file);
    study::emit_slurm(st, a.file, a.out, a.o, std::cout);
  } catch (const study::SlurmOptionError& e) {
    std::fprintf(stderr, "delam: error: %s\n", e.what());
    throw CLI::RuntimeError(kUsageExit);
  }
}

/// `delam study emit-slurm STUDY -o DIR [sbatch options]`: emit_slurm_scripts.
void add_emit_slurm_command(CLI::App* study) {
  auto* emit = study->add_subcommand(
      "emit-slurm",
      "Write the study as an sbatch array (one task per case) and a dependent collect task");
  auto a = std::make_shared<EmitSlurmArgs>();
  emit->add_option("STUDY", a->file, "study TOML file")->required();
  emit->add_option("-o,--output", a->out,
                   "directory for the batch scripts (must not exist or be empty)")
      ->required();
  add_slurm_options(emit, *a);
  emit->callback([emit, a] { emit_slurm_scripts(emit, *a); });
}

/// `delam report DIR`: DIR/report/index.html (and --junit).
void add_report_command(CLI::App& app) {
  auto* report = app.add_subcommand(
      "report", "Static HTML report of a study directory: DIR/report/index.html");
  auto a = std::make_shared<StudyArgs>();
  report->add_option("DIR", a->out, "study directory (written by delam study run)")->required();
  report->add_option("--junit", a->junit,
                     "also write a JUnit XML file (one test case per comparison)");
  report->add_flag("--no-plots", a->no_plots, "no study-level figures");
  report->callback([a] {
    study::ReportOptions o;
    o.junit = a->junit;
    o.plots = !a->no_plots;
    const auto r = study::write_report(a->out, o, std::cerr);
    fmt::print("{}\n", std::filesystem::absolute(r.index).string());
  });
}

/// `delam validate [STUDY]`: the study run and its report; throws CLI::RuntimeError(2) when a
/// required comparison did not pass.
void run_validation(StudyArgs& a) {
  const std::filesystem::path file =
      a.study.empty() ? study::default_validation_study() : std::filesystem::path(a.study);
  const study::Study st = study::read_study(file);
  if (a.out.empty()) a.out = fmt::format("runs/validate-{}-{}", st.name, stamp());
  // --junit is checked before the study runs, not found wrong after it.
  if (!a.junit.empty()) {
    std::vector<NamedInput> inputs{{"STUDY", file}};
    for (const auto& in : st.inputs) inputs.push_back({"study input", in});
    a.junit = study::check_junit_path(a.junit, a.out, inputs).string();
  }
  if (!a.run.resume && a.run.np == 1 && !a.run.jobs) {
    // Default split of this machine: LAMMPS on up to 2 ranks, the rest for other steps.
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    a.run.np = std::min(2, cores);
  }
  const study::RunSummary s = study::run_study(st, a.out, a.run, std::cerr);
  study::ReportOptions ro;
  ro.junit = a.junit;
  const auto r = study::write_report(a.out, ro, std::cerr);
  fmt::print("validation report: {}\n", std::filesystem::absolute(r.index).string());
  if (s.required_failed > 0) {
    std::fprintf(stderr, "delam: validate: %d required comparison(s) did not pass\n",
                 s.required_failed);
    throw CLI::RuntimeError(2);
  }
}

/// `delam validate [STUDY] [-o DIR] [--junit FILE] [run options]`: run_validation.
void add_validate_command(CLI::App& app, const std::vector<std::string>& cmdline) {
  auto* validate = app.add_subcommand("validate",
                                      "Run a validation study and its report (default: the smoke "
                                      "validation study); exit status 2 "
                                      "when a required comparison does not pass");
  auto a = std::make_shared<StudyArgs>();
  validate->add_option("STUDY", a->study,
                       "study TOML file (default: inputs/studies/smoke-validation.toml)");
  validate->add_option("-o,--output", a->out,
                       "study directory (default runs/validate-<study>-<date>-<time>)");
  validate->add_option("--junit", a->junit,
                       "also write a JUnit XML file (one test case per comparison)");
  add_run_options(validate, *a);
  validate->callback([a, cmdline] {
    a->run.command_line = cmdline;
    run_validation(*a);
  });
}

}  // namespace

void add_study_commands(CLI::App& app, int argc, char** argv) {
  const std::vector<std::string> cmdline = command_line(argc, argv);
  auto* cmd = app.add_subcommand(
      "study", "Studies: cases from axes over scenario keys, run, resumed, on Slurm");
  cmd->require_subcommand(1);
  add_run_command(cmd, cmdline);
  add_check_command(cmd);
  add_status_command(cmd);
  add_emit_slurm_command(cmd);
  add_report_command(app);
  add_validate_command(app, cmdline);
}

}  // namespace delam::cli
