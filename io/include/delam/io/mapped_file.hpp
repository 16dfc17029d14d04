#pragma once
// A whole file mapped read-only into memory (mmap), for parsing large text files without copies.
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "delam/common/input_file.hpp"

namespace delam::io {

class MappedFile {
 public:
  /// Map `path` read-only. Throws delam::InputError (naming the file) if it cannot be opened,
  /// is not a regular file (directory, FIFO, device) or is larger than `max_bytes`
  /// (delam::open_input_file); `what` names the expected content in those messages.
  explicit MappedFile(const std::filesystem::path& path, std::string_view what = "input file",
                      std::uint64_t max_bytes = kMaxDataFileBytes);
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&&) = delete;
  ~MappedFile();

  std::string_view text() const { return {data_, size_}; }
  std::size_t size() const { return size_; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace delam::io
