#include "lammps_runner.hpp"

#include <fmt/format.h>

#include <sstream>

#include "delam/common/error.hpp"
#include "delam/common/process.hpp"

namespace delam::properties::detail {

std::vector<std::string> run_lammps(const std::string& lmp, const std::filesystem::path& dir,
                                    const std::string& input) {
  const auto exe = find_executable(lmp);
  if (!exe) throw Error(fmt::format("LAMMPS executable '{}' not found (install lammps)", lmp));
  std::vector<std::string> lines;
  std::string error;
  ProcessOptions opt;
  opt.working_dir = dir;
  const ProcessResult r =
      run_process({exe->string(), "-in", input, "-log", "log.lammps", "-nocite"}, opt,
                  [&](std::string_view line) {
                    lines.emplace_back(line);
                    if (error.empty() && line.rfind("ERROR", 0) == 0) error = std::string(line);
                  });
  if (!r.ok() || !error.empty())
    throw Error(
        fmt::format("LAMMPS failed on {} ({}): {}", (dir / input).string(), r.describe(),
                    error.empty() ? "see " + (dir / "log.lammps").string() : one_line(error)));
  return lines;
}

std::vector<std::vector<double>> tagged(const std::vector<std::string>& lines,
                                        const std::string& tag) {
  std::vector<std::vector<double>> out;
  for (const auto& line : lines) {
    if (line.rfind(tag + " ", 0) != 0) continue;
    std::istringstream in(line.substr(tag.size()));
    std::vector<double> v;
    double x;
    while (in >> x) v.push_back(x);
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace delam::properties::detail
