#pragma once
// Values that go into Slurm batch scripts (`delam study emit-slurm`, `delam atomistic run --emit
// slurm`), checked against the syntax sbatch documents for them. #SBATCH lines are parsed by
// sbatch, not bash, and are not unquoted: only values that need no quoting may go there; every
// other value is written as a single-quoted bash word (shell_word).
#include <string>

#include "delam/common/error.hpp"

namespace delam {

/// A value that cannot go into a batch script: what() is "KEY = VALUE: why", control characters
/// of VALUE shown as \n, \t, \xNN and an empty VALUE as "" (a usage error for the CLI).
class SlurmValueError : public Error {
 public:
  SlurmValueError(const std::string& key, const std::string& value, const std::string& why);
};

/// Slurm's --time syntax ("M", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S", decimal digits) in
/// seconds, at least 60 (Slurm's limits have a granularity of a minute). Throws SlurmValueError.
long slurm_time_seconds(const std::string& key, const std::string& text);

/// A Slurm name (partition, account, QOS, job name): letters, digits and - _ . (and commas
/// between names when `list`), not starting with '-'. Throws SlurmValueError.
void check_slurm_name(const std::string& key, const std::string& value, bool list);

/// A module name for `module load`: letters, digits and - _ . / +, not starting with '-'.
void check_module_name(const std::string& key, const std::string& value);

/// sbatch --mem: decimal digits with an optional K, M, G or T suffix, not 0.
void check_slurm_memory(const std::string& key, const std::string& value);

/// A path or command word written quoted into a script: non-empty, no control characters.
void check_script_word(const std::string& key, const std::string& value);

/// `value` as one single-quoted bash word ('it'\''s').
std::string shell_word(const std::string& value);

}  // namespace delam
