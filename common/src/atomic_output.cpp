#include "delam/common/atomic_output.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/output_path.hpp"

namespace delam {
namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  temp_ = target_;
  temp_ += fmt::format(".tmp-{}", ::getpid());
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_)
    throw Error(fmt::format("{}: cannot write: {}", target_.string(), std::strerror(errno)));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw Error(fmt::format("{}: write failed: {}", target_.string(), std::strerror(errno)));
}

void AtomicFile::commit() {
  if (!file_) throw Error(fmt::format("{}: committed twice", target_.string()));
  bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  ok = (std::fclose(file_) == 0) && ok;
  file_ = nullptr;
  std::error_code ec;
  if (ok) fs::rename(temp_, target_, ec);
  if (!ok || ec) {
    fs::remove(temp_, ec);
    throw Error(fmt::format("{}: could not be written completely", target_.string()));
  }
}

void write_file_atomically(const fs::path& target, std::string_view text) {
  AtomicFile file(target);
  file.write(text);
  file.commit();
}

StagedDirectory::StagedDirectory(fs::path target, ExistingOutput mode) {
  // The same checks as every command's -o (trailing slash, dangling link, non-empty target,
  // leftover staging directory), so that library callers get them too.
  target_ = normalize_output_path(target.string(), mode == ExistingOutput::resume
                                                       ? OutputKind::resumable_directory
                                                       : OutputKind::new_directory);
  staging_ = target_;
  staging_ += ".partial";
  std::error_code ec;
  if (mode == ExistingOutput::resume && fs::exists(staging_, ec)) {
    if (!fs::is_directory(staging_, ec))
      throw Error(fmt::format("{}: exists and is not a directory", staging_.string()));
    resumed_ = true;  // from here on it is never removed: it holds the interrupted run
    return;
  }
  fs::create_directories(staging_, ec);
  if (ec)
    throw Error(
        fmt::format("{}: cannot create output directory: {}", staging_.string(), ec.message()));
  created_ = true;
}

StagedDirectory::~StagedDirectory() {
  // Only a staging directory this object created is removed; an earlier one (resumed, or kept
  // for --resume) stays exactly as it is.
  if (created_ && !committed_ && !keep_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedDirectory::require_resumable(std::string_view scenario_text,
                                        const fs::path& scenario_file) const {
  if (!resumed_)
    throw Error(fmt::format("{}: nothing to resume (no {} from an interrupted run)",
                            target_.string(), staging_.string()));
  if (read_input_file(staging_ / "scenario.toml", "scenario file", kMaxScenarioBytes) !=
      scenario_text)
    throw InputError(
        scenario_file.string(), 0,
        fmt::format("differs from the scenario of the interrupted run in {}", staging_.string()));
}

void StagedDirectory::commit() {
  std::error_code ec;
  if (fs::exists(target_, ec)) fs::remove(target_, ec);  // an empty directory, checked above
  fs::rename(staging_, target_, ec);
  if (ec)
    throw Error(fmt::format("{}: cannot move finished output into place: {}", target_.string(),
                            ec.message()));
  committed_ = true;
}

}  // namespace delam
