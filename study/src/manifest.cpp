#include "delam/study/manifest.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/study/runner.hpp"

namespace delam::study {
using json = nlohmann::json;

json read_study_manifest(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw InputError(file.string(), 0,
                     "no study manifest here (not a `delam study run` output directory)");
  const std::string text = read_input_file(file, "study manifest", kMaxJsonBytes);
  json m;
  try {
    m = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file.string(), 0,
                     fmt::format("malformed JSON: {}", one_line(e.what()).substr(0, 160)));
  }
  if (!m.is_object() || m.value("format", "") != "delam-study")
    throw InputError(file.string(), 0, "format",
                     m.is_object() ? m.value("format", "(missing)") : "(not an object)",
                     "expected \"delam-study\"");
  if (m.value("version", 0) != kManifestVersion)
    throw InputError(
        file.string(), 0, "version", std::to_string(m.value("version", 0)),
        fmt::format("unsupported study manifest version (this delam reads {})", kManifestVersion));
  check_study_manifest_shape(file, m);
  return m;
}

void write_study_manifest(const std::filesystem::path& file, const json& m) {
  write_file_atomically(file, m.dump(2) + "\n");
}

ManifestLock::ManifestLock(const std::filesystem::path& study_dir) {
  const std::filesystem::path file = study_dir / "manifest.lock";
  fd_ = ::open(file.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw Error(
        fmt::format("{}: cannot open the manifest lock: {}", file.string(), std::strerror(errno)));
  struct flock lk {};
  lk.l_type = F_WRLCK;
  lk.l_whence = SEEK_SET;  // l_start = l_len = 0: the whole file
  int rc;
  while ((rc = ::fcntl(fd_, F_SETLKW, &lk)) != 0 && errno == EINTR) {
  }
  if (rc != 0) {
    const int err = errno;
    ::close(fd_);
    throw Error(
        fmt::format("{}: cannot lock the study manifest ({}): the file system of the study "
                    "directory must support POSIX (fcntl) locks",
                    file.string(), std::strerror(err)));
  }
}

ManifestLock::~ManifestLock() {
  // Closing the descriptor releases the lock (after the manifest's rename is complete).
  ::close(fd_);
}

json without_timings(json m) {
  m.erase("invocations");
  auto strip = [](json& step) {
    for (const char* k : {"wall_s", "started", "finished", "pid", "pid_start_ticks", "pid_identity",
                          "host", "adopted"})
      step.erase(k);
  };
  for (json& c : m["cases"])
    for (json& s : c["steps"]) strip(s);
  for (json& c : m["comparisons"])
    if (c.contains("step")) strip(c["step"]);
  return m;
}

}  // namespace delam::study
