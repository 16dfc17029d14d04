#include "delam/common/confined_path.hpp"

#include <fmt/format.h>

#include <system_error>

#include "delam/common/error.hpp"

namespace delam {
namespace fs = std::filesystem;

fs::path confined_path(const fs::path& root, std::string_view root_name,
                       const fs::path& source_file, std::string_view key,
                       std::string_view relative) {
  const std::string source = source_file.string();
  const std::string shown = one_line(relative).substr(0, 200);
  if (relative.empty()) throw InputError(source, 0, key, "\"\"", "empty path");
  const fs::path rel{std::string(relative)};
  if (rel.is_absolute())
    throw InputError(source, 0, key, shown,
                     fmt::format("absolute path: {} names files inside its {} only",
                                 source_file.filename().string(), root_name));
  const fs::path lexical = rel.lexically_normal();
  if (!lexical.empty() && *lexical.begin() == "..")
    throw InputError(source, 0, key, shown, fmt::format("the path leaves the {}", root_name));
  if (lexical.empty() || lexical == ".")
    throw InputError(source, 0, key, shown,
                     fmt::format("names the {} itself, not a file in it", root_name));
  // Symbolic links: the resolved path must still lie inside the resolved root.
  std::error_code ec;
  const fs::path resolved_root = fs::weakly_canonical(root, ec);
  const fs::path resolved = fs::weakly_canonical(root / lexical, ec);
  if (ec) throw InputError(source, 0, key, shown, "cannot resolve: " + ec.message());
  const fs::path inside = resolved.lexically_relative(resolved_root);
  if (inside.empty() || inside == "." || *inside.begin() == "..")
    throw InputError(source, 0, key, shown,
                     fmt::format("resolves (through a symlink) to {}, outside the {}",
                                 resolved.string(), root_name));
  return root / lexical;
}

}  // namespace delam
