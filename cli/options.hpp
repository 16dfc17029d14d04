#pragma once
// Option checking shared by every subcommand: validators that name the option, the value and the
// allowed range in words, and the one-line usage-error formatter (exit status 2).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace delam::cli {

/// Exit status of a usage error (bad option, missing argument, value out of range).
inline constexpr int kUsageExit = 2;

/// Upper bound of every step / iteration count option: 10^12 steps are years of wall time on the
/// smallest sheet (the smoke sheet runs ~2 x 10^4 steps/s), so a larger value is a typo.
inline constexpr std::int64_t kMaxStepCount = 1'000'000'000'000;

/// Upper bounds of the parallelism options, shared by every command: threads of one native CG
/// run (a process of more threads than this has no cores to run on), MPI ranks of one LAMMPS run,
/// steps a study runs at once and the cores it shares.
inline constexpr std::int64_t kMaxThreads = 1024;
inline constexpr std::int64_t kMaxRanks = 100000;
inline constexpr std::int64_t kMaxJobs = 4096;
inline constexpr std::int64_t kMaxCores = 65536;

/// An integer in [lo, hi] (`unit` names what it counts, e.g. "steps"); the whole text must be
/// the number, so "1e3", "10x", "99999999999999999999" (out of 64-bit range) are refused.
CLI::Validator integer_in(std::int64_t lo, std::int64_t hi, const std::string& unit);

/// A finite number in [lo, hi] (or (lo, hi] when `exclude_lo`), in `unit` (e.g. "A", "eV/A");
/// nan and inf are refused.
CLI::Validator number_in(double lo, double hi, const std::string& unit, bool exclude_lo = false);

/// One of `names` exactly.
CLI::Validator one_of(const std::vector<std::string>& names);

/// --help: each option's type, allowed range and unit, and its default in words:
/// "--steps INT in 0..10^12 steps (default: none: the criterion)".
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override;
};

/// CLI11 failure message: "delam: error: ..." on one line, with a pointer to --help.
std::string usage_error_message(const CLI::App* app, const CLI::Error& e);

/// `delam --version`: the version, the git revision it was configured from, and the LAMMPS
/// executable it finds ($DELAM_LMP, else lmp on PATH) with that executable's version line.
std::string version_text();

}  // namespace delam::cli
