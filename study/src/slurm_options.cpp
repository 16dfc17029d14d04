// Validation of every value `delam study emit-slurm` writes into a batch script, against the
// syntax sbatch documents for it (delam/common/slurm_syntax.hpp) and the study.
#include <fmt/format.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <limits>

#include "delam/study/runner.hpp"
#include "delam/study/slurm.hpp"

namespace delam::study {
namespace fs = std::filesystem;

namespace {

void check_count(const std::string& key, int v, int max, const char* what) {
  if (v < 1 || v > max)
    throw SlurmOptionError(key, std::to_string(v), fmt::format("must be 1 to {} ({})", max, what));
}

}  // namespace

void check_slurm_options(const Study& st, const SlurmOptions& o) {
  check_slurm_name("study name (the job name)", st.name, false);
  if (!o.partition.empty()) check_slurm_name("--partition", o.partition, true);
  if (!o.account.empty()) check_slurm_name("--account", o.account, false);
  if (!o.qos.empty()) check_slurm_name("--qos", o.qos, false);
  slurm_time_seconds("--time", o.time);
  slurm_time_seconds("--collect-time", o.collect_time);
  for (const auto& [model, t] : o.model_time) {
    bool used = false;
    for (const Case& c : st.cases)
      for (const std::string& m : c.models) used = used || m == model;
    if (!used)
      throw SlurmOptionError("--time-for", model + "=" + t,
                             fmt::format("study {} runs no model {}", st.name, model));
    slurm_time_seconds(fmt::format("--time-for {}", model), t);
  }
  if (!o.mem.empty()) check_slurm_memory("--mem", o.mem);
  check_count("--threads", o.threads, kMaxSlurmThreads, "one Slurm task's CPUs");
  check_count("--np", o.np, kMaxSlurmRanks, "one Slurm task's MPI ranks");
  for (const std::string& m : o.modules) check_module_name("--module", m);
  if (!o.env_file.empty()) {
    check_script_word("--env-file", o.env_file.string());
    std::error_code ec;
    if (!fs::is_regular_file(o.env_file, ec) || ::access(o.env_file.c_str(), R_OK) != 0)
      throw SlurmOptionError("--env-file", o.env_file.string(),
                             "not a readable file (each task sources it)");
  }
  if (!o.delam.empty()) check_script_word("--delam", o.delam.string());
  if (!o.study_dir.empty()) check_script_word("--study-dir", o.study_dir.string());
  check_script_word("--lmp", o.lmp);
  check_script_word("--mpirun", o.mpirun);
}

}  // namespace delam::study
