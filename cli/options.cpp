#include "options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "delam/common/error.hpp"
#include "delam/common/process.hpp"
#include "delam/common/version.hpp"

namespace delam::cli {
namespace {

// A validator's message starts with "= VALUE: ..."; CLI11 prefixes "NAME: ", and
// usage_error_message() turns "NAME: = VALUE" into "NAME = VALUE" (the format of every delam
// error, KEY = VALUE: why).
constexpr std::string_view kValueMark = ": = ";

/// 5 -> "5", 1e-06 -> "1e-6", 1000000 -> "1e6".
std::string words(double x) {
  if (x == std::floor(x) && std::fabs(x) < 1e4) return fmt::format("{:.0f}", x);
  std::string text = fmt::format("{:g}", x);
  for (const char* from : {"e+0", "e+", "e-0"}) {
    const auto at = text.find(from);
    if (at != std::string::npos) {
      text.replace(at, std::string_view(from).size(), from[1] == '-' ? "e-" : "e");
      break;
    }
  }
  return text;
}

std::string range_words(std::int64_t lo, std::int64_t hi) {
  if (hi == kMaxStepCount) return fmt::format("{} to 10^12", lo);
  return fmt::format("{} to {}", lo, hi);
}

}  // namespace

CLI::Validator integer_in(std::int64_t lo, std::int64_t hi, const std::string& unit) {
  const std::string range = range_words(lo, hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::int64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (ec == std::errc::result_out_of_range)
          return fmt::format("= {}: out of range (allowed: {} {})", text, range, unit);
        if (ec != std::errc() || ptr != end)
          return fmt::format("= {}: not an integer (allowed: {} {})", text, range, unit);
        if (v < lo || v > hi)
          return fmt::format("= {}: out of range (allowed: {} {})", text, range, unit);
        return {};
      },
      fmt::format("{}..{} {}", lo, hi == kMaxStepCount ? "10^12" : std::to_string(hi), unit),
      "integer_in");
}

CLI::Validator number_in(double lo, double hi, const std::string& unit, bool exclude_lo) {
  const std::string range = fmt::format("{} {} and at most {} {}", exclude_lo ? "above" : "from",
                                        words(lo), words(hi), unit);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size())
          return fmt::format("= {}: not a number (allowed: {})", text, range);
        if (!std::isfinite(v))
          return fmt::format("= {}: not a finite number (allowed: {})", text, range);
        if (v < lo || v > hi || (exclude_lo && v == lo))
          return fmt::format("= {}: out of range (allowed: {})", text, range);
        return {};
      },
      fmt::format("{}{}..{} {}", exclude_lo ? ">" : "", words(lo), words(hi), unit), "number_in");
}

CLI::Validator one_of(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : "|") + n;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        for (const auto& n : names)
          if (text == n) return {};
        return fmt::format("= {}: unknown name (allowed: {})", text, list);
      },
      "", "one_of");  // the option's type name lists the names
}

std::string HelpFormatter::make_option_opts(const CLI::Option* opt) const {
  if (!opt->get_option_text().empty() || opt->get_type_name().empty())
    return CLI::Formatter::make_option_opts(opt);  // flags: off unless given
  // "INT:0..10^12 steps" (CLI11 joins type and validator) -> "INT in 0..10^12 steps".
  std::string type = opt->get_type_name();
  if (const auto colon = type.find(':'); colon != std::string::npos) type.replace(colon, 1, " in ");
  std::string out = " " + type;
  if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
  if (opt->get_required())
    out += " REQUIRED";
  else
    out += " (default: " +
           (opt->get_default_str().empty() || opt->get_default_str() == "[]"
                ? std::string("none")
                : opt->get_default_str()) +
           ")";
  return out;
}

std::string usage_error_message(const CLI::App* app, const CLI::Error& e) {
  std::string text = one_line(e.what());
  if (const auto at = text.find(kValueMark); at != std::string::npos)
    text.replace(at, kValueMark.size(), " = ");
  // The deepest subcommand parsed so far: its --help lists what it accepts.
  std::string command = "delam";
  for (const CLI::App* a = app; !a->get_subcommands().empty();) {
    a = a->get_subcommands().front();
    command += " " + a->get_name();
  }
  return fmt::format("delam: error: {} (see: {} --help)\n", text, command);
}

std::string version_text() {
  std::string text = fmt::format("delam {} (git {})\n", version(), git_revision());
  const char* env = std::getenv("DELAM_LMP");
  const std::string name = env && *env ? env : "lmp";
  const auto lmp = find_executable(name);
  if (!lmp) return text + fmt::format("LAMMPS: '{}' not found (on PATH, or $DELAM_LMP)", name);
  // `lmp -h` starts with the version banner: "Large-scale Atomic/Molecular Massively Parallel
  // Simulator - 29 Sep 2021 - Update 2".
  std::string banner;
  try {
    run_process({lmp->string(), "-h"}, {}, [&](std::string_view line) {
      if (banner.empty() && line.find("Simulator") != std::string_view::npos) banner = line;
    });
  } catch (const Error& err) {
    banner = fmt::format("cannot run it: {}", err.what());
  }
  return text + fmt::format("LAMMPS: {}: {}", lmp->string(),
                            banner.empty() ? "no version line in `lmp -h`" : one_line(banner));
}

}  // namespace delam::cli
