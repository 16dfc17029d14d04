#pragma once
// A small RAII layer over the HDF5 C library: files, groups, whole datasets and attributes.
// Errors become delam::Error (writing) or delam::InputError (reading) naming file and object.
// hid_t is carried as std::int64_t so that this header does not pull in hdf5.h.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace delam::io::h5 {

/// An open HDF5 object (file, group, dataset, ...) closed on destruction.
class Object {
 public:
  Object() = default;
  Object(std::int64_t id, std::string file, std::string path)
      : id_(id), file_(std::move(file)), path_(std::move(path)) {}
  Object(Object&& o) noexcept;
  Object& operator=(Object&& o) noexcept;
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  ~Object();

  std::int64_t id() const { return id_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }  ///< path inside the file, for messages
  void close();

 private:
  std::int64_t id_ = -1;
  std::string file_, path_;
};

/// A file or group: create children, write whole datasets and attributes, read them back.
class Node : public Object {
 public:
  using Object::Object;

  /// Create a child group (intermediate groups too). Throws delam::Error if it exists.
  Node create_group(std::string_view name);
  /// Open an existing child group; throws delam::InputError if absent.
  Node group(std::string_view name) const;
  bool exists(std::string_view name) const;
  /// True if the paths `a` and `b` (relative to this node) are hard links to one object.
  bool same_object(std::string_view a, std::string_view b) const;
  /// Names of the direct children (groups and datasets), in creation/alphabetical order.
  std::vector<std::string> children() const;

  /// Whole datasets; `dims` is the shape (row-major), product equal to the data size.
  void write(std::string_view name, std::span<const double> data,
             const std::vector<std::uint64_t>& dims);
  void write(std::string_view name, std::span<const std::int64_t> data,
             const std::vector<std::uint64_t>& dims);
  void write(std::string_view name, std::span<const std::int32_t> data,
             const std::vector<std::uint64_t>& dims);
  void write(std::string_view name, std::span<const std::uint8_t> data,
             const std::vector<std::uint64_t>& dims);
  /// A scalar variable-length UTF-8 string dataset.
  void write_string(std::string_view name, std::string_view text);

  /// Read a whole dataset converted to the requested type; `dims` receives its shape.
  std::vector<double> read_doubles(std::string_view name,
                                   std::vector<std::uint64_t>* dims = nullptr) const;
  std::vector<std::int64_t> read_ints(std::string_view name,
                                      std::vector<std::uint64_t>* dims = nullptr) const;
  std::string read_string(std::string_view name) const;

  /// Attributes on this node (or on the child object `on`, when given).
  void attr(std::string_view name, std::string_view value, std::string_view on = {});
  void attr(std::string_view name, double value, std::string_view on = {});
  void attr(std::string_view name, std::int64_t value, std::string_view on = {});
  void attr(std::string_view name, const std::vector<std::string>& values,
            std::string_view on = {});
  void attr(std::string_view name, const std::vector<std::int64_t>& values,
            std::string_view on = {});
  bool has_attr(std::string_view name, std::string_view on = {}) const;
  std::string attr_string(std::string_view name, std::string_view on = {}) const;
  std::vector<std::string> attr_strings(std::string_view name, std::string_view on = {}) const;
  std::vector<std::int64_t> attr_ints(std::string_view name, std::string_view on = {}) const;
  double attr_double(std::string_view name, std::string_view on = {}) const;

  std::string child_path(std::string_view name) const;
};

/// Create (truncate) a file for writing.
Node create_file(const std::filesystem::path& path);
/// Open a file read-only; throws delam::InputError if it is not an HDF5 file.
Node open_file(const std::filesystem::path& path);
/// True if the file starts with the HDF5 signature.
bool is_hdf5_file(const std::filesystem::path& path);

/// Refuse to read a dataset whose declared size is not in the file: its logical size
/// (elements x file type size, bytes) must not exceed the bytes it stores, or 1100 x those for a
/// filtered (compressed) dataset (deflate, the densest HDF5 filter, compresses at most ~1032:1).
/// Throws delam::InputError naming `file` and `path` with the declared and stored sizes. Call it
/// before allocating a buffer for any part of the dataset: a damaged or hostile header can declare
/// 1e12 elements in a small file.
void require_stored(std::int64_t dataset, std::string_view file, std::string_view path);

/// Silence the HDF5 library's own error printing (errors are reported by delam instead).
void quiet_hdf5_errors();

}  // namespace delam::io::h5
