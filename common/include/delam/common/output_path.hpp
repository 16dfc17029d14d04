#pragma once
// The one place where every command's -o is checked, before any work: the path is normalised
// (trailing slashes, "a/./b", symbolic links to existing places resolved) or refused (empty, ".",
// a dangling symbolic link, an existing non-empty directory, a leftover "<dir>.partial", a path
// that is also one of the command's inputs). Commands and StagedDirectory both call it.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace delam {

/// What a command writes at its -o path.
enum class OutputKind {
  new_directory,        ///< a directory built as "<dir>.partial" (must not exist or be empty)
  resumable_directory,  ///< the same, but an existing "<dir>.partial" is continued (--resume)
  file,                 ///< one file, written atomically (an existing file is replaced)
};

/// An input of the command, named as the user gave it ("--data", "SCENARIO").
struct NamedInput {
  std::string what;
  std::filesystem::path path;
};

/// Normalise or refuse the output path `raw` given as option `option` (e.g. "-o"):
/// - empty, ".", "..", "/" are refused (they name no new directory or file);
/// - trailing slashes and "." / ".." components are removed lexically ("out/" -> "out");
/// - a symbolic link to an existing place is resolved to it; a dangling one is refused;
/// - directories: an existing target must be an empty directory, and "<target>.partial" must not
///   exist (new_directory) -- it holds an interrupted run, which is never removed;
/// - file: an existing directory, a path ending in '/', or a folder that does not exist (or is no
///   directory) is refused;
/// - the output may not be one of `inputs` (filesystem equivalence) nor contain one, and a file
///   may not lie inside an input that is a directory (a study or run directory the command reads).
/// Returns the path to write; throws delam::Error with a one-line reason.
std::filesystem::path normalize_output_path(std::string_view raw, OutputKind kind,
                                            const std::vector<NamedInput>& inputs = {},
                                            std::string_view option = "-o");

}  // namespace delam
