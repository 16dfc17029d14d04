#pragma once
// The one check of every path delam reads from a file inside a run or study directory (run.json
// "scenario" and "outputs", a study manifest's case names, comparison ids and properties outputs):
// the path must name something inside that directory, so that a tampered or copied manifest can
// make delam read or write nothing outside it.
#include <filesystem>
#include <string>
#include <string_view>

namespace delam {

/// `relative` (read from `source_file` under `key`) resolved inside `root`: root / relative,
/// lexically normalised. Refused with delam::InputError "SOURCE: KEY = VALUE: why" when it is
/// empty, absolute, climbs out with "..", names `root` itself (".", "a/.."), or resolves through a
/// symbolic link to a place outside `root` (links are followed as far as the path exists).
/// `root_name` says what root is in messages ("run directory", "study directory").
std::filesystem::path confined_path(const std::filesystem::path& root, std::string_view root_name,
                                    const std::filesystem::path& source_file, std::string_view key,
                                    std::string_view relative);

}  // namespace delam
