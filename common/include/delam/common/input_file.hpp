#pragma once
// Opening and reading input files safely: every file delam reads whole goes through
// read_input_file(), every file it maps goes through open_input_file(). Both refuse, quickly and
// with a one-line delam::InputError naming the file, a path that is a directory, a FIFO, a device
// or a socket (a FIFO is opened non-blocking, so nothing waits on a writer) and a file larger than
// the caller's limit, before reading a byte. The limits for each kind of input are below and in
// README "Input limits".
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace delam {

/// Size limits of inputs, bytes. A scenario TOML, a tolerance file and run.json / setup.json
/// are small text files; data and dump files are mapped, not copied, and may be large.
inline constexpr std::uint64_t kMaxScenarioBytes = std::uint64_t{16} << 20;       ///< 16 MiB
inline constexpr std::uint64_t kMaxJsonBytes = std::uint64_t{16} << 20;           ///< 16 MiB
inline constexpr std::uint64_t kMaxDataFileBytes = std::uint64_t{32} << 30;       ///< 32 GiB
inline constexpr std::uint64_t kMaxCheckpointBytes = std::uint64_t{32} << 30;     ///< 32 GiB
inline constexpr std::uint64_t kMaxPotentialFileBytes = std::uint64_t{64} << 20;  ///< 64 MiB

/// An open regular file: its descriptor (owned, closed on destruction) and size in bytes.
class InputFile {
 public:
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&&) = delete;
  ~InputFile();
  int fd() const { return fd_; }
  std::uint64_t size() const { return size_; }

 private:
  friend InputFile open_input_file(const std::filesystem::path&, std::string_view, std::uint64_t);
  InputFile(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// Open `file` for reading. `what` names the expected content in messages ("scenario file").
/// Throws delam::InputError "FILE: cannot open WHAT: <errno text>", "FILE: is a directory, not a
/// WHAT", "FILE: is a FIFO / device / socket, not a regular file (WHAT)" or "FILE: is N bytes,
/// more than the M-byte limit for a WHAT".
InputFile open_input_file(const std::filesystem::path& file, std::string_view what,
                          std::uint64_t max_bytes);

/// The whole content of `file` (checked as open_input_file does). Throws delam::InputError also
/// when the read fails or the file grows past `max_bytes` while it is read.
std::string read_input_file(const std::filesystem::path& file, std::string_view what,
                            std::uint64_t max_bytes);

/// "1.5 GiB", "12 KiB", "37 bytes": a byte count for messages.
std::string format_bytes(double bytes);

}  // namespace delam
