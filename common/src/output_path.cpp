#include "delam/common/output_path.hpp"

#include <fmt/format.h>

#include <system_error>

#include "delam/common/error.hpp"

namespace delam {
namespace fs = std::filesystem;

namespace {

/// `p` with symbolic links resolved as far as the path exists (never throws).
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p, ec).lexically_normal() : r;
}

/// True when `inner` is `outer` or lies below it (both resolved).
bool inside(const fs::path& inner, const fs::path& outer) {
  const fs::path rel = resolved(inner).lexically_relative(resolved(outer));
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

fs::path normalize_output_path(std::string_view raw, OutputKind kind,
                               const std::vector<NamedInput>& inputs, std::string_view option) {
  auto refuse = [&](const std::string& why) -> Error {
    return Error(fmt::format("{} = \"{}\": {}", option, raw, why));
  };
  if (raw.empty()) throw refuse("empty output path (name the output to create)");
  const bool names_directory = raw.back() == '/';
  fs::path p = fs::path(raw).lexically_normal();
  while (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  if (p.empty() || !p.has_relative_path() || p.filename() == "." || p.filename() == "..")
    throw refuse(kind == OutputKind::file ? "names no file to create"
                                          : "names no new directory (give its name, e.g. -o out)");
  if (kind == OutputKind::file && names_directory)
    throw refuse("ends in '/': a file name is expected");

  std::error_code ec;
  const fs::file_status link = fs::symlink_status(p, ec);
  if (fs::is_symlink(link)) {
    const fs::path to = fs::read_symlink(p, ec);
    if (!fs::exists(p, ec))
      throw refuse(fmt::format(
          "is a symbolic link to {}, which does not exist (remove the link, or give its target)",
          to.string()));
    p = fs::canonical(p, ec);
    if (ec) throw refuse(fmt::format("cannot resolve the symbolic link: {}", ec.message()));
  }

  const bool exists = fs::exists(p, ec);
  if (kind == OutputKind::file) {
    if (exists && fs::is_directory(p, ec)) throw refuse("is a directory; a file name is expected");
    // The file is written as "<file>.tmp-PID" beside it and renamed: its folder must exist now,
    // not be found missing after the work.
    const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    if (!fs::exists(folder, ec))
      throw refuse(fmt::format("its folder {} does not exist (create it first)", folder.string()));
    if (!fs::is_directory(folder, ec))
      throw refuse(fmt::format("{} is not a directory", folder.string()));
  } else {
    if (exists && !fs::is_directory(p, ec))
      throw Error(fmt::format("{}: output exists and is not a directory (choose another {})",
                              p.string(), option));
    if (exists && !fs::is_empty(p, ec))
      throw Error(fmt::format("{}: output exists and is not empty (remove it or choose another {})",
                              p.string(), option));
    fs::path staging = p;
    staging += ".partial";
    if (kind == OutputKind::new_directory && fs::exists(fs::symlink_status(staging, ec)))
      throw Error(fmt::format(
          "{}: exists (an interrupted or failed output of an earlier command; `coarse run "
          "--resume` continues a run, otherwise remove it or choose another {})",
          staging.string(), option));
  }

  for (const NamedInput& in : inputs) {
    if (in.path.empty() || !fs::exists(in.path, ec)) continue;
    const bool same = exists && fs::equivalent(in.path, p, ec);
    fs::path staging = p;
    staging += ".partial";
    const bool contained =
        kind != OutputKind::file && (inside(in.path, p) || inside(in.path, staging));
    if (same || contained)
      throw refuse(fmt::format("{} {} (refusing to write over an input of this command)",
                               same ? "is the input" : "contains the input",
                               in.what + " " + in.path.string()));
    // A file inside an input directory (a study or run directory the command reads) could be
    // one of the files the command reads or replaces there.
    if (kind == OutputKind::file && fs::is_directory(in.path, ec) && inside(p, in.path))
      throw refuse(
          fmt::format("lies inside the input {} (refusing to write into a directory "
                      "this command reads)",
                      in.what + " " + in.path.string()));
  }
  return p;
}

}  // namespace delam
