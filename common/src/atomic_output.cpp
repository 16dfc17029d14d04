#include "delam/common/atomic_output.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "delam/common/error.hpp"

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

StagedDirectory::StagedDirectory(fs::path target, ExistingOutput mode)
    : target_(std::move(target)) {
  if (target_.empty()) throw Error("output directory: empty path");
  staging_ = target_;
  staging_ += ".partial";
  std::error_code ec;
  if (fs::exists(target_, ec) && !(fs::is_directory(target_) && fs::is_empty(target_)))
    throw Error(fmt::format("{}: output exists and is not empty (remove it or choose another -o)",
                            target_.string()));
  if (fs::exists(staging_, ec)) {
    if (mode == ExistingOutput::resume) {
      resumed_ = true;
      return;
    }
    fs::remove_all(staging_, ec);
    if (ec)
      throw Error(fmt::format("{}: cannot remove stale staging directory: {}", staging_.string(),
                              ec.message()));
  }
  fs::create_directories(staging_, ec);
  if (ec)
    throw Error(
        fmt::format("{}: cannot create output directory: {}", staging_.string(), ec.message()));
}

StagedDirectory::~StagedDirectory() {
  if (!committed_ && !keep_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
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
