#pragma once
// Outputs that never look finished unless they are: files are written under a temporary name
// and renamed on commit(); directories are filled as "<dir>.partial" and renamed on commit().
#include <cstdio>
#include <filesystem>
#include <string_view>

namespace delam {

/// A file written to "<target>.tmp-<pid>" and renamed to <target> by commit().
/// Destroying it uncommitted removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  void write(std::string_view text);
  std::FILE* handle() { return file_; }
  /// Flush, fsync and rename into place. Throws delam::Error on any I/O failure.
  void commit();
  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_, temp_;
  std::FILE* file_ = nullptr;
};

/// Write a whole file atomically.
void write_file_atomically(const std::filesystem::path& target, std::string_view text);

/// How a StagedDirectory treats an existing target.
enum class ExistingOutput {
  refuse,  ///< error if the target exists and is not empty, or "<target>.partial" exists
  resume,  ///< reuse "<target>.partial" if present (for --resume)
};

/// An output directory built as "<target>.partial" and renamed to <target> by commit().
/// The target is checked by normalize_output_path (output_path.hpp). On destruction without
/// commit a staging directory this object created is removed, unless keep_on_failure() was
/// called (runs keep their checkpoints there for --resume); a resumed one is never removed.
class StagedDirectory {
 public:
  StagedDirectory(std::filesystem::path target, ExistingOutput mode);
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  ~StagedDirectory();

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  /// True when an earlier "<target>.partial" was found and reused.
  bool resumed() const { return resumed_; }
  /// The --resume preconditions every resumable run shares, checked before anything is
  /// written: an interrupted run was found (else delam::Error "nothing to resume") and its
  /// scenario.toml holds `scenario_text` (else delam::InputError naming `scenario_file`).
  void require_resumable(std::string_view scenario_text,
                         const std::filesystem::path& scenario_file) const;
  void keep_on_failure() { keep_ = true; }
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false, keep_ = false, resumed_ = false, created_ = false;
};

}  // namespace delam
