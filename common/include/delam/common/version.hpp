#pragma once
#include <string_view>

namespace delam {
/// The delam version ("major.minor.patch"), written into every file delam produces.
std::string_view version();
}  // namespace delam
