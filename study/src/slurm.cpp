#include "delam/study/slurm.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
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

std::string header(const std::string& job, const SlurmOptions& o, const std::string& time) {
  std::string h = fmt::format("#SBATCH --job-name={}\n#SBATCH --time={}\n", job, time);
  if (!o.partition.empty()) h += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.account.empty()) h += fmt::format("#SBATCH --account={}\n", o.account);
  return h;
}

void check_word(const std::string& what, const std::string& v) {
  for (char c : v)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
          c == ':' || c == ','))
      throw InputError(what, 0, what, v,
                       "use only letters, digits and - _ . : , (it goes into #SBATCH lines)");
}

}  // namespace

int emit_slurm(const Study& st, const fs::path& study_file, const fs::path& dir,
               const SlurmOptions& opt, std::ostream& report) {
  SlurmOptions o = opt;
  check_word("--partition", o.partition);
  check_word("--account", o.account);
  check_word("--time", o.time);
  check_word("--collect-time", o.collect_time);
  if (o.delam.empty()) o.delam = self_executable();
  const fs::path study_dir =
      o.study_dir.empty() ? fs::absolute(dir / "study") : fs::absolute(o.study_dir);
  const fs::path file = fs::absolute(study_file);
  StagedDirectory staged(dir, ExistingOutput::refuse);
  const fs::path tmp = staged.path();

  bool lammps = false, coarse = false;
  for (const Case& c : st.cases)
    for (const std::string& m : c.models) {
      lammps = lammps || find_model(m)->uses_lammps;
      coarse = coarse || m == "coarse";
    }
  const int ntasks = lammps ? o.np : 1;
  const int cpus = coarse ? o.threads : 1;
  const std::size_t n = st.cases.size();
  const fs::path logs = fs::absolute(dir) / "logs";

  std::string cases;
  for (const Case& c : st.cases) cases += " " + sh(c.name);
  const std::string common = fmt::format("delam={}\nstudy={}\nout={}\n", sh(o.delam.string()),
                                         sh(file.string()), sh(study_dir.string()));

  std::string array = "#!/bin/bash\n" + header("delam-" + st.name, o, o.time);
  array += fmt::format(
      "#SBATCH --array=0-{}\n#SBATCH --ntasks={}\n#SBATCH --cpus-per-task={}\n#SBATCH "
      "--output={}/case-%a.out\n"
      "# One task per case of study {} ({} cases): its runs (every LAMMPS run on {} MPI rank(s), "
      "every\n"
      "# native CG run on {} thread(s)) and their measurements. A task whose case is complete "
      "does\n"
      "# nothing: resubmitting (./submit.sh) reruns only the cases that are missing.\n"
      "set -euo pipefail\n{}cases=({})\ncase_name=${{cases[$SLURM_ARRAY_TASK_ID]}}\n"
      "exec \"$delam\" study run \"$study\" -o \"$out\" --resume --case \"$case_name\" --jobs 1 "
      "--cores {} --np {} --threads {} --mpirun {}\n",
      n - 1, ntasks, cpus, logs.string(), st.name, n, o.np, o.threads, common, cases,
      std::max(ntasks, cpus), o.np, o.threads, sh(o.mpirun));

  std::string collect =
      "#!/bin/bash\n" + header("delam-" + st.name + "-collect", o, o.collect_time);
  collect += fmt::format(
      "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --output={}/collect.out\n"
      "# After the case array (submit.sh adds --dependency=afterany:<array job>): the comparisons "
      "of\n"
      "# study {} over whatever cases completed, then the report and its JUnit file.\n"
      "set -euo pipefail\n{}"
      "\"$delam\" study run \"$study\" -o \"$out\" --resume --comparisons-only --jobs 1\n"
      "\"$delam\" report \"$out\" --junit \"$out/report/junit.xml\"\n",
      logs.string(), st.name, common);

  std::string submit = fmt::format(
      "#!/bin/bash\n# Submit study {}: the case array, then the collect task depending on it. Run "
      "it again\n"
      "# after a partial failure: only the cases that are not complete are submitted.\n"
      "set -euo pipefail\ncd \"$(dirname \"$0\")\"\nmkdir -p {}\n{}"
      "if [ ! -f \"$out/manifest.json\" ]; then\n  \"$delam\" study run \"$study\" -o \"$out\" "
      "--plan-only\nfi\n"
      "indices=$(\"$delam\" study status \"$out\" --array-indices)\n"
      "if [ -n \"$indices\" ]; then\n"
      "  array_job=$(sbatch --parsable --array=\"$indices\" run-cases.sbatch)\n"
      "  collect_job=$(sbatch --parsable --dependency=afterany:\"${{array_job%%;*}}\" "
      "collect.sbatch)\n"
      "  echo \"submitted cases [$indices] as job $array_job, collect as job $collect_job\"\n"
      "else\n  collect_job=$(sbatch --parsable collect.sbatch)\n"
      "  echo \"every case is complete; submitted collect as job $collect_job\"\nfi\n",
      st.name, sh(logs.string()), common);

  write_file_atomically(tmp / "run-cases.sbatch", array);
  write_file_atomically(tmp / "collect.sbatch", collect);
  write_file_atomically(tmp / "submit.sh", submit);
  for (const char* f : {"run-cases.sbatch", "collect.sbatch", "submit.sh"})
    ::chmod((tmp / f).c_str(), 0755);
  staged.commit();
  report << fmt::format(
      "Slurm jobs of study {} ({} cases) written to {}: submit with {}/submit.sh; the study writes "
      "to {}\n",
      st.name, n, dir.string(), dir.string(), study_dir.string());
  return static_cast<int>(n);
}

}  // namespace delam::study
