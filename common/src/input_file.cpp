#include "delam/common/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "delam/common/error.hpp"

namespace delam {

InputFile::InputFile(InputFile&& other) noexcept : fd_(other.fd_), size_(other.size_) {
  other.fd_ = -1;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string format_bytes(double bytes) {
  if (bytes < 1024) return fmt::format("{:.0f} bytes", bytes);
  const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int k = -1;
  while (bytes >= 1024 && k < 5) {
    bytes /= 1024;
    ++k;
  }
  return bytes >= 1024 ? fmt::format("{:.3g} {}", bytes, units[k])
                       : fmt::format("{:.4g} {}", bytes, units[k]);
}

InputFile open_input_file(const std::filesystem::path& file, std::string_view what,
                          std::uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0)
    throw InputError(file.string(), 0,
                     fmt::format("cannot open {}: {}", what, std::strerror(errno)));
  InputFile guard(fd, 0);
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError(file.string(), 0,
                     fmt::format("cannot stat {}: {}", what, std::strerror(errno)));
  if (S_ISDIR(st.st_mode))
    throw InputError(file.string(), 0, fmt::format("is a directory, not a {}", what));
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISFIFO(st.st_mode)                         ? "a FIFO"
                       : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                       : S_ISSOCK(st.st_mode)                       ? "a socket"
                                                                    : "not a regular file";
    throw InputError(file.string(), 0,
                     fmt::format("is {}, not a regular file (expected a {})", kind, what));
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes)
    throw InputError(file.string(), 0,
                     fmt::format("is {}{}, more than the {} limit for a {}",
                                 format_bytes(static_cast<double>(size)),
                                 size >= 1024 ? fmt::format(" ({} bytes)", size) : std::string(),
                                 format_bytes(static_cast<double>(max_bytes)), what));
  // Back to blocking reads for a regular file (O_NONBLOCK has no effect on them anyway).
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  InputFile out(guard.fd_, size);
  guard.fd_ = -1;
  return out;
}

std::string read_input_file(const std::filesystem::path& file, std::string_view what,
                            std::uint64_t max_bytes) {
  InputFile in = open_input_file(file, what, max_bytes);
  std::string text;
  text.resize(static_cast<std::size_t>(in.size()));
  std::size_t got = 0;
  // Read until end of file: a file that grows while it is read is taken up to max_bytes.
  while (true) {
    if (got == text.size()) {
      if (text.size() >= max_bytes + 1) break;
      text.resize(static_cast<std::size_t>(
          std::min<std::uint64_t>(max_bytes + 1, std::max<std::size_t>(4096, 2 * text.size()))));
    }
    const ::ssize_t n = ::read(in.fd(), text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(file.string(), 0,
                       fmt::format("cannot read {}: {}", what, std::strerror(errno)));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > max_bytes)
    throw InputError(file.string(), 0,
                     fmt::format("grew past the {} limit for a {} while it was read",
                                 format_bytes(static_cast<double>(max_bytes)), what));
  text.resize(got);
  return text;
}

}  // namespace delam
