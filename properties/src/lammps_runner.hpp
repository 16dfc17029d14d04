#pragma once
// Running one LAMMPS input of a properties experiment and reading its tagged lines.
#include <filesystem>
#include <string>
#include <vector>

namespace delam::properties::detail {

/// Run `lmp -in input -log log.lammps -nocite` in dir (argument vector, no shell). Returns every
/// output line. Throws delam::Error naming the log when LAMMPS fails or prints ERROR.
std::vector<std::string> run_lammps(const std::string& lmp, const std::filesystem::path& dir,
                                    const std::string& input);

/// The numbers after "TAG " on every line starting with it, in order.
std::vector<std::vector<double>> tagged(const std::vector<std::string>& lines,
                                        const std::string& tag);

}  // namespace delam::properties::detail
