#pragma once
#include <string_view>

namespace delam {
/// The delam version ("major.minor.patch"), written into every file delam produces.
std::string_view version();
/// The git revision the build was configured from (`git describe --always --dirty`, at cmake
/// time), or "unknown".
std::string_view git_revision();
}  // namespace delam
