#include "delam/common/slurm_syntax.hpp"

#include <fmt/format.h>

#include <cctype>
#include <vector>

namespace delam {
namespace {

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

bool digits(const std::string& s, std::size_t max) {
  return !s.empty() && s.size() <= max && s.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

SlurmValueError::SlurmValueError(const std::string& key, const std::string& value,
                                 const std::string& why)
    : Error(fmt::format("{} = {}: {}", key, shown(value), why)) {}

long slurm_time_seconds(const std::string& key, const std::string& text) {
  const std::string why =
      "not a Slurm time limit: use MINUTES, MINUTES:SECONDS, HOURS:MINUTES:SECONDS, DAYS-HOURS, "
      "DAYS-HOURS:MINUTES or DAYS-HOURS:MINUTES:SECONDS (sbatch --time)";
  std::string rest = text;
  long days = -1;
  if (const auto dash = rest.find('-'); dash != std::string::npos) {
    if (!digits(rest.substr(0, dash), 6)) throw SlurmValueError(key, text, why);
    days = std::stol(rest.substr(0, dash));
    rest = rest.substr(dash + 1);
  }
  std::vector<long> f;
  std::size_t at = 0;
  for (;;) {
    const auto colon = rest.find(':', at);
    const std::string part = rest.substr(at, colon == std::string::npos ? colon : colon - at);
    if (!digits(part, 9)) throw SlurmValueError(key, text, why);
    f.push_back(std::stol(part));
    if (colon == std::string::npos) break;
    at = colon + 1;
  }
  long s = 0;
  if (days >= 0) {  // D-H, D-H:M, D-H:M:S
    if (f.size() > 3 || f[0] > 23 || (f.size() > 1 && f[1] > 59) || (f.size() > 2 && f[2] > 59))
      throw SlurmValueError(key, text, why);
    s = days * 86400 + f[0] * 3600 + (f.size() > 1 ? f[1] * 60 : 0) + (f.size() > 2 ? f[2] : 0);
  } else if (f.size() == 1) {  // M
    s = f[0] * 60;
  } else if (f.size() == 2) {  // M:S
    if (f[1] > 59) throw SlurmValueError(key, text, why);
    s = f[0] * 60 + f[1];
  } else if (f.size() == 3) {  // H:M:S
    if (f[1] > 59 || f[2] > 59) throw SlurmValueError(key, text, why);
    s = f[0] * 3600 + f[1] * 60 + f[2];
  } else {
    throw SlurmValueError(key, text, why);
  }
  if (s <= 0) throw SlurmValueError(key, text, "a zero time limit (Slurm would refuse the job)");
  if (s < 60)
    throw SlurmValueError(key, text,
                          "under a minute: Slurm's time limits have a granularity of a minute");
  return s;
}

void check_slurm_name(const std::string& key, const std::string& v, bool list) {
  if (v.empty()) throw SlurmValueError(key, v, "empty (leave the option out instead)");
  for (unsigned char c : v)
    if (!(std::isalnum(c) || c == '-' || c == '_' || c == '.' || (list && c == ',')))
      throw SlurmValueError(
          key, v,
          fmt::format("use only letters, digits and - _ .{} (it goes into an #SBATCH line, which "
                      "sbatch does not unquote)",
                      list ? " , (a comma-separated list)" : ""));
  if (v.front() == '-' || v.front() == ',' || v.back() == ',' || v.find(",,") != v.npos)
    throw SlurmValueError(key, v, "not a Slurm name (starts with - or has an empty list item)");
}

void check_module_name(const std::string& key, const std::string& m) {
  if (m.empty()) throw SlurmValueError(key, m, "empty module name");
  for (unsigned char c : m)
    if (!(std::isalnum(c) || std::string("-_./+").find(static_cast<char>(c)) != std::string::npos))
      throw SlurmValueError(key, m,
                            "a module name has only letters, digits and - _ . / + (it becomes "
                            "`module load NAME`; use an environment file for anything else)");
  if (m.front() == '-') throw SlurmValueError(key, m, "a module name, not an option");
}

void check_slurm_memory(const std::string& key, const std::string& v) {
  const bool unit = !v.empty() && std::isalpha(static_cast<unsigned char>(v.back()));
  const std::string num = unit ? v.substr(0, v.size() - 1) : v;
  const char u = unit ? static_cast<char>(std::toupper(static_cast<unsigned char>(v.back()))) : 'M';
  if (!digits(num, 12) || std::string("KMGT").find(u) == std::string::npos)
    throw SlurmValueError(key, v,
                          "not a Slurm memory size: a number of megabytes, or with a suffix K, M, "
                          "G or T (sbatch --mem), e.g. 4G");
  if (std::stoll(num) == 0)
    throw SlurmValueError(key, v, "0 asks Slurm for all of a node's memory: give the size");
}

void check_script_word(const std::string& key, const std::string& v) {
  if (v.empty()) throw SlurmValueError(key, v, "empty");
  for (unsigned char c : v)
    if (c < 0x20 || c == 0x7f)
      throw SlurmValueError(key, v, "a path with a newline or control character");
}

std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace delam
