// Validation of every value `delam study emit-slurm` writes into a batch script, against the
// syntax sbatch documents for it (sbatch(1): --time, --mem, names) and what bash can quote.
// #SBATCH lines are parsed by sbatch, not bash: only values that need no quoting may go there.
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

/// The value as the message shows it: control characters escaped, "" when empty.
std::string shown(const std::string& v) {
  if (v.empty()) return "\"\"";
  std::string out;
  for (unsigned char c : v) {
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  return out;
}

bool has_control(const std::string& v) {
  for (unsigned char c : v)
    if (c < 0x20 || c == 0x7f) return true;
  return false;
}

/// A Slurm name (partition, account, QOS, job name): letters, digits, - _ . and, where a list
/// is allowed, commas between names.
void check_name(const std::string& key, const std::string& v, bool list) {
  if (v.empty()) throw SlurmOptionError(key, v, "empty (leave the option out instead)");
  for (unsigned char c : v)
    if (!(std::isalnum(c) || c == '-' || c == '_' || c == '.' || (list && c == ',')))
      throw SlurmOptionError(
          key, v,
          fmt::format("use only letters, digits and - _ .{} (it goes into an #SBATCH line, which "
                      "sbatch does not unquote)",
                      list ? " , (a comma-separated list)" : ""));
  if (v.front() == '-' || v.front() == ',' || v.back() == ',' || v.find(",,") != v.npos)
    throw SlurmOptionError(key, v, "not a Slurm name (starts with - or has an empty list item)");
}

void check_path(const std::string& key, const std::string& v) {
  if (v.empty()) throw SlurmOptionError(key, v, "empty path");
  if (has_control(v)) throw SlurmOptionError(key, v, "a path with a newline or control character");
}

void check_count(const std::string& key, int v, int max) {
  if (v < 1 || v > max)
    throw SlurmOptionError(key, std::to_string(v),
                           fmt::format("must be 1 to {} (one Slurm task's CPUs)", max));
}

}  // namespace

SlurmOptionError::SlurmOptionError(const std::string& key, const std::string& value,
                                   const std::string& why)
    : Error(fmt::format("{} = {}: {}", key, shown(value), why)) {}

long slurm_time_seconds(const std::string& key, const std::string& text) {
  const std::string why =
      "not a Slurm time limit: use MINUTES, MINUTES:SECONDS, HOURS:MINUTES:SECONDS, DAYS-HOURS, "
      "DAYS-HOURS:MINUTES or DAYS-HOURS:MINUTES:SECONDS (sbatch --time)";
  std::string rest = text;
  long days = -1;
  if (const auto dash = rest.find('-'); dash != std::string::npos) {
    const std::string d = rest.substr(0, dash);
    if (d.empty() || d.size() > 6 || d.find_first_not_of("0123456789") != std::string::npos)
      throw SlurmOptionError(key, text, why);
    days = std::stol(d);
    rest = rest.substr(dash + 1);
  }
  std::vector<long> f;
  std::size_t at = 0;
  for (;;) {
    const auto colon = rest.find(':', at);
    const std::string part = rest.substr(at, colon == std::string::npos ? colon : colon - at);
    if (part.empty() || part.size() > 9 ||
        part.find_first_not_of("0123456789") != std::string::npos)
      throw SlurmOptionError(key, text, why);
    f.push_back(std::stol(part));
    if (colon == std::string::npos) break;
    at = colon + 1;
  }
  long s = 0;
  if (days >= 0) {  // D-H, D-H:M, D-H:M:S
    if (f.size() > 3 || f[0] > 23 || (f.size() > 1 && f[1] > 59) || (f.size() > 2 && f[2] > 59))
      throw SlurmOptionError(key, text, why);
    s = days * 86400 + f[0] * 3600 + (f.size() > 1 ? f[1] * 60 : 0) + (f.size() > 2 ? f[2] : 0);
  } else if (f.size() == 1) {  // M
    s = f[0] * 60;
  } else if (f.size() == 2) {  // M:S
    if (f[1] > 59) throw SlurmOptionError(key, text, why);
    s = f[0] * 60 + f[1];
  } else if (f.size() == 3) {  // H:M:S
    if (f[1] > 59 || f[2] > 59) throw SlurmOptionError(key, text, why);
    s = f[0] * 3600 + f[1] * 60 + f[2];
  } else {
    throw SlurmOptionError(key, text, why);
  }
  if (s <= 0) throw SlurmOptionError(key, text, "a zero time limit (Slurm would refuse the job)");
  if (s < 60)
    throw SlurmOptionError(key, text,
                           "under a minute: Slurm's time limits have a granularity of a minute");
  return s;
}

void check_slurm_options(const Study& st, const SlurmOptions& o) {
  check_name("study name (the job name)", st.name, false);
  if (!o.partition.empty()) check_name("--partition", o.partition, true);
  if (!o.account.empty()) check_name("--account", o.account, false);
  if (!o.qos.empty()) check_name("--qos", o.qos, false);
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
  if (!o.mem.empty()) {
    const std::string digits =
        o.mem.substr(0, std::isalpha(static_cast<unsigned char>(o.mem.back())) ? o.mem.size() - 1
                                                                               : o.mem.size());
    const char unit = static_cast<char>(std::toupper(static_cast<unsigned char>(o.mem.back())));
    if (digits.empty() || digits.size() > 12 ||
        digits.find_first_not_of("0123456789") != std::string::npos ||
        (std::isalpha(static_cast<unsigned char>(o.mem.back())) &&
         std::string("KMGT").find(unit) == std::string::npos))
      throw SlurmOptionError("--mem", o.mem,
                             "not a Slurm memory size: a number of megabytes, or with a suffix "
                             "K, M, G or T (sbatch --mem), e.g. 4G");
    if (std::stoll(digits) == 0)
      throw SlurmOptionError("--mem", o.mem,
                             "0 asks Slurm for all of a node's memory: give the size");
  }
  check_count("--threads", o.threads, kMaxSlurmThreads);
  check_count("--np", o.np, kMaxSlurmRanks);
  for (const std::string& m : o.modules) {
    if (m.empty()) throw SlurmOptionError("--module", m, "empty module name");
    for (unsigned char c : m)
      if (!(std::isalnum(c) ||
            std::string("-_./+").find(static_cast<char>(c)) != std::string::npos))
        throw SlurmOptionError("--module", m,
                               "a module name has only letters, digits and - _ . / + (it becomes "
                               "`module load NAME`; use --env-file for anything else)");
    if (m.front() == '-') throw SlurmOptionError("--module", m, "a module name, not an option");
  }
  if (!o.env_file.empty()) {
    check_path("--env-file", o.env_file.string());
    std::error_code ec;
    if (!fs::is_regular_file(o.env_file, ec) || ::access(o.env_file.c_str(), R_OK) != 0)
      throw SlurmOptionError("--env-file", o.env_file.string(),
                             "not a readable file (each task sources it)");
  }
  if (!o.delam.empty()) check_path("--delam", o.delam.string());
  if (!o.study_dir.empty()) check_path("--study-dir", o.study_dir.string());
  check_path("--lmp", o.lmp);
  check_path("--mpirun", o.mpirun);
}

}  // namespace delam::study
