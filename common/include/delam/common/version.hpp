#pragma once
#include <string_view>

namespace delam {
/// The delam version ("major.minor.patch"), written into every file delam produces.
std::string_view version();
/// The git revision delam was built from ("<40 hex>[-dirty]": `git rev-parse HEAD`, "-dirty" when
/// tracked files had changes; cmake/DelamGitRevision.cmake at every build), or "unknown".
std::string_view git_revision();
}  // namespace delam
