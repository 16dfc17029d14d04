#pragma once
// A whole file mapped read-only into memory (mmap), for parsing large text files without copies.
#include <filesystem>
#include <string_view>

namespace delam::io {

class MappedFile {
 public:
  /// Map `path` read-only. Throws delam::InputError (naming the file) if it cannot be opened.
  explicit MappedFile(const std::filesystem::path& path);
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
