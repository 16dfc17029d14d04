#include "delam/io/mapped_file.hpp"

#include <fmt/format.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

#include "delam/common/error.hpp"

namespace delam::io {

MappedFile::MappedFile(const std::filesystem::path& path, std::string_view what,
                       std::uint64_t max_bytes) {
  const InputFile in = open_input_file(path, what, max_bytes);
  size_ = static_cast<std::size_t>(in.size());
  if (size_ > 0) {
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, in.fd(), 0);
    if (p == MAP_FAILED)
      throw InputError(path.string(), 0, fmt::format("cannot map file: {}", std::strerror(errno)));
    ::madvise(p, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const char*>(p);
  }
}

MappedFile::MappedFile(MappedFile&& other) noexcept : data_(other.data_), size_(other.size_) {
  other.data_ = nullptr;
  other.size_ = 0;
}

MappedFile::~MappedFile() {
  if (data_) ::munmap(const_cast<char*>(data_), size_);
}

}  // namespace delam::io
