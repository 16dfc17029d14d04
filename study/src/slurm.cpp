#include "delam/study/slurm.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/scenario/models.hpp"
#include "delam/study/runner.hpp"

namespace delam::study {
namespace fs = std::filesystem;

namespace {

/// A word for bash in single quotes.
std::string sh(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The #SBATCH lines every job shares. Every value here was checked by check_slurm_options to
/// need no quoting (sbatch reads these lines itself, not bash).
std::string header(const std::string& job, const SlurmOptions& o, const std::string& time) {
  std::string h = fmt::format("#SBATCH --job-name={}\n#SBATCH --time={}\n", job, time);
  if (!o.partition.empty()) h += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.account.empty()) h += fmt::format("#SBATCH --account={}\n", o.account);
  if (!o.qos.empty()) h += fmt::format("#SBATCH --qos={}\n", o.qos);
  return h;
}

/// What every job runs before delam: `module load` of each module and the environment file
/// (before `set -u`: module scripts often read unset variables), then the paths as variables.
std::string prologue(const SlurmOptions& o, const std::string& common) {
  std::string p;
  for (const std::string& m : o.modules)
    p += fmt::format(
        "module load {} || {{ echo \"delam job: module load {} failed\" >&2; exit 1; "
        "}}\n",
        sh(m), m);
  if (!o.env_file.empty()) p += fmt::format("source {}\n", sh(fs::absolute(o.env_file).string()));
  return p + "set -euo pipefail\n" + common;
}

/// The time limit of each case: the longest --time-for of its models, else --time.
std::vector<std::string> case_times(const Study& st, const SlurmOptions& o) {
  std::vector<std::string> t;
  for (const Case& c : st.cases) {
    std::string best = o.time;
    long best_s = -1;
    for (const std::string& m : c.models)
      if (auto it = o.model_time.find(m); it != o.model_time.end()) {
        const long s = slurm_time_seconds("--time-for", it->second);
        if (s > best_s) best = it->second, best_s = s;
      }
    t.push_back(best);
  }
  return t;
}

}  // namespace

int emit_slurm(const Study& st, const fs::path& study_file, const fs::path& dir,
               const SlurmOptions& opt, std::ostream& report) {
  SlurmOptions o = opt;
  if (o.delam.empty()) o.delam = self_executable();
  check_slurm_options(st, o);
  for (const auto& [key, p] : {std::pair<const char*, fs::path>{"-o", dir}, {"STUDY", study_file}})
    for (unsigned char c : p.string())
      if (c < 0x20 || c == 0x7f)
        throw SlurmOptionError(key, p.string(), "a path with a newline or control character");
  const fs::path study_dir =
      o.study_dir.empty() ? fs::absolute(dir / "study") : fs::absolute(o.study_dir);
  const fs::path file = fs::absolute(study_file);
  StagedDirectory staged(dir, ExistingOutput::refuse);
  const fs::path tmp = staged.path();

  // A task gets --np MPI ranks when a model of the study runs under MPI and --threads cores per
  // task when one runs on threads (the registry's uses_mpi / uses_threads).
  bool mpi = false, threads = false;
  for (const Case& c : st.cases)
    for (const std::string& m : c.models) {
      mpi = mpi || scenario::model_by_study_name(m)->uses_mpi;
      threads = threads || scenario::model_by_study_name(m)->uses_threads;
    }
  const int ntasks = mpi ? o.np : 1;
  const int cpus = threads ? o.threads : 1;
  const std::size_t n = st.cases.size();

  std::string cases, times;
  // Appended in two steps: `" " + sh(...)` makes GCC 12 warn -Wrestrict (a false positive,
  // GCC PR 105329) wherever it inlines that concatenation.
  for (const Case& c : st.cases) (cases += ' ') += sh(c.name);
  for (const std::string& t : case_times(st, o)) (times += ' ') += sh(t);
  const std::string common =
      fmt::format("delam={}\nstudy={}\nout={}\nlmp={}\nmpirun={}\n", sh(o.delam.string()),
                  sh(file.string()), sh(study_dir.string()), sh(o.lmp), sh(o.mpirun));

  std::string array = "#!/bin/bash\n" + header("delam-" + st.name, o, o.time);
  if (!o.mem.empty()) array += fmt::format("#SBATCH --mem={}\n", o.mem);
  array += fmt::format(
      "#SBATCH --array=0-{}\n#SBATCH --ntasks={}\n#SBATCH --cpus-per-task={}\n"
      "# One task per case of study {} ({} cases): its runs (every LAMMPS run on the task's\n"
      "# $SLURM_NTASKS MPI ranks, every native CG run on its $SLURM_CPUS_PER_TASK threads) and "
      "their\n"
      "# measurements. A task whose case is complete does nothing: resubmitting (./submit.sh) "
      "reruns\n"
      "# only the cases that are missing. Submit with submit.sh (it sets --output, the time of\n"
      "# each case and the indices to run).\n"
      "{}cases=({})\ncase_name=${{cases[$SLURM_ARRAY_TASK_ID]}}\n"
      "np=${{SLURM_NTASKS:-{}}}\nthreads=${{SLURM_CPUS_PER_TASK:-{}}}\n"
      "exec \"$delam\" study run \"$study\" -o \"$out\" --resume --case \"$case_name\" --jobs 1 "
      "--cores $(( np > threads ? np : threads )) --np \"$np\" --threads \"$threads\" --lmp "
      "\"$lmp\" --mpirun \"$mpirun\"\n",
      n - 1, ntasks, cpus, st.name, n, prologue(o, common), cases, ntasks, cpus);

  std::string collect =
      "#!/bin/bash\n" + header("delam-" + st.name + "-collect", o, o.collect_time);
  collect += fmt::format(
      "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
      "# After the case array (submit.sh adds --dependency=afterany:<array jobs>): the "
      "comparisons of\n"
      "# study {} over whatever cases completed, then the report and its JUnit file.\n"
      "{}"
      "\"$delam\" study run \"$study\" -o \"$out\" --resume --comparisons-only --jobs 1\n"
      // The JUnit file beside the study directory, not in it: no command writes into a study it
      // reads (issue 23), and the study's parent always exists.
      "\"$delam\" report \"$out\" --junit \"$out-junit.xml\"\n",
      st.name, prologue(o, common));

  std::string submit = fmt::format(
      "#!/bin/bash\n# Submit study {}: the case array (one per time limit), then the collect "
      "task depending on\n"
      "# it. Run it again after a partial failure: only the cases that are not complete are "
      "submitted.\n"
      "# Each submission is recorded in $out/slurm/jobs.tsv (delam study status reads it).\n"
      "set -euo pipefail\ncd \"$(dirname \"$0\")\"\n{}"
      "if [ ! -f \"$out/manifest.json\" ]; then\n  \"$delam\" study run \"$study\" -o \"$out\" "
      "--plan-only\nfi\n"
      "mkdir -p \"$out/slurm\"\n"
      "# The time limit of each case (the longest --time-for of its models, else --time).\n"
      "times=({})\n"
      "indices=$(\"$delam\" study status \"$out\" --array-indices)\n"
      "if [ -n \"$indices\" ]; then\n"
      "  declare -A by_time=()\n"
      "  IFS=, read -ra todo <<<\"$indices\"\n"
      "  for i in \"${{todo[@]}}\"; do\n"
      "    t=${{times[$i]}}\n"
      "    by_time[$t]=\"${{by_time[$t]:+${{by_time[$t]}},}}$i\"\n"
      "  done\n"
      "  deps=\"\"\n"
      "  for t in \"${{!by_time[@]}}\"; do\n"
      "    job=$(sbatch --parsable --array=\"${{by_time[$t]}}\" --time=\"$t\" "
      "--output=\"$out/slurm/case-%A_%a.out\" run-cases.sbatch)\n"
      "    job=${{job%%;*}}\n"
      "    printf '%s\\t%s\\n' \"$job\" \"${{by_time[$t]}}\" >>\"$out/slurm/jobs.tsv\"\n"
      "    deps=\"$deps:$job\"\n"
      "    echo \"submitted cases [${{by_time[$t]}}] (--time=$t) as job $job\"\n"
      "  done\n"
      "  collect_job=$(sbatch --parsable --dependency=afterany\"$deps\" "
      "--output=\"$out/slurm/collect-%j.out\" collect.sbatch)\n"
      "  echo \"submitted collect as job ${{collect_job%%;*}} (after job(s) ${{deps#:}})\"\n"
      "else\n"
      "  collect_job=$(sbatch --parsable --output=\"$out/slurm/collect-%j.out\" "
      "collect.sbatch)\n"
      "  echo \"every case is complete; submitted collect as job ${{collect_job%%;*}}\"\n"
      "fi\n",
      st.name, common, times);

  write_file_atomically(tmp / "run-cases.sbatch", array);
  write_file_atomically(tmp / "collect.sbatch", collect);
  write_file_atomically(tmp / "submit.sh", submit);
  for (const char* f : {"run-cases.sbatch", "collect.sbatch", "submit.sh"})
    ::chmod((tmp / f).c_str(), 0755);
  staged.commit();
  report << fmt::format(
      "Slurm jobs of study {} ({} cases) written to {}: submit with {}/submit.sh; the study writes "
      "to {} (task output in {}/slurm/)\n",
      st.name, n, dir.string(), dir.string(), study_dir.string(), study_dir.string());
  return static_cast<int>(n);
}

}  // namespace delam::study
