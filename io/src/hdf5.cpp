#include "delam/io/hdf5.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>

#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"

namespace delam::io::h5 {

static_assert(std::is_same_v<hid_t, std::int64_t>, "delam::io::h5 carries hid_t as int64_t");

void quiet_hdf5_errors() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

namespace {

[[noreturn]] void write_fail(const std::string& file, const std::string& what) {
  throw Error(fmt::format("{}: HDF5 write failed: {}", file, what));
}
[[noreturn]] void read_fail(const std::string& file, const std::string& what) {
  throw InputError(file, 0, what);
}

std::string join(const std::string& base, std::string_view name) {
  if (base.empty() || base == "/") return fmt::format("/{}", name);
  return fmt::format("{}/{}", base, name);
}

/// Attribute target: the node itself or a child object.
struct Target {
  hid_t id;
  bool owned;
  ~Target() {
    if (owned) H5Oclose(id);
  }
};

Target target(const Node& n, std::string_view on, bool for_write) {
  if (on.empty()) return {n.id(), false};
  hid_t o = H5Oopen(n.id(), std::string(on).c_str(), H5P_DEFAULT);
  if (o < 0) {
    if (for_write) write_fail(n.file(), fmt::format("no object {}", n.child_path(on)));
    read_fail(n.file(), fmt::format("HDF5 object {} is missing", n.child_path(on)));
  }
  return {o, true};
}

hid_t vlen_string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void write_attr_raw(const Node& n, std::string_view name, std::string_view on, hid_t type,
                    hid_t space, const void* data) {
  Target t = target(n, on, true);
  const std::string nm(name);
  if (H5Aexists(t.id, nm.c_str()) > 0) H5Adelete(t.id, nm.c_str());
  hid_t a = H5Acreate2(t.id, nm.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0 || H5Awrite(a, type, data) < 0) {
    if (a >= 0) H5Aclose(a);
    write_fail(n.file(),
               fmt::format("attribute {} on {}", nm, on.empty() ? n.path() : n.child_path(on)));
  }
  H5Aclose(a);
}

template <class T>
void write_dataset(Node& n, std::string_view name, hid_t memtype, hid_t filetype,
                   std::span<const T> data, const std::vector<std::uint64_t>& dims) {
  std::uint64_t count = 1;
  for (auto d : dims) count *= d;
  if (count != data.size())
    throw Error(fmt::format("{}: dataset {}: {} values for shape of {} elements", n.file(),
                            n.child_path(name), data.size(), count));
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  hid_t space = dims.empty() ? H5Screate(H5S_SCALAR)
                             : H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (!dims.empty() && count >= 4096) {
    // Compress large fields; chunk along the first dimension.
    std::vector<hsize_t> chunk = hd;
    std::uint64_t inner = 1;
    for (std::size_t k = 1; k < chunk.size(); ++k) inner *= chunk[k];
    chunk[0] = std::max<hsize_t>(
        1, std::min<hsize_t>(hd[0], (1u << 16) / std::max<std::uint64_t>(inner, 1)));
    H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl, 4);
  }
  const std::string nm(name);
  hid_t d = H5Dcreate2(n.id(), nm.c_str(), filetype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  H5Sclose(space);
  if (d < 0) write_fail(n.file(), fmt::format("cannot create dataset {}", n.child_path(name)));
  herr_t st = data.empty() ? 0 : H5Dwrite(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  H5Dclose(d);
  if (st < 0) write_fail(n.file(), fmt::format("cannot write dataset {}", n.child_path(name)));
}

template <class T>
std::vector<T> read_dataset(const Node& n, std::string_view name, hid_t memtype,
                            std::vector<std::uint64_t>* dims) {
  const std::string nm(name);
  if (!n.exists(name))
    read_fail(n.file(), fmt::format("HDF5 dataset {} is missing", n.child_path(name)));
  hid_t d = H5Dopen2(n.id(), nm.c_str(), H5P_DEFAULT);
  if (d < 0) read_fail(n.file(), fmt::format("{} is not a dataset", n.child_path(name)));
  try {
    require_stored(d, n.file(), n.child_path(name));
  } catch (...) {
    H5Dclose(d);
    throw;
  }
  hid_t space = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> hd(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space, hd.data(), nullptr);
  H5Sclose(space);
  std::uint64_t count = 1;
  for (auto v : hd) count *= v;
  std::vector<T> out(count);
  if (count > 0 && H5Dread(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    H5Dclose(d);
    read_fail(n.file(), fmt::format("cannot read dataset {} as numbers", n.child_path(name)));
  }
  H5Dclose(d);
  if (dims) dims->assign(hd.begin(), hd.end());
  return out;
}

}  // namespace

void require_stored(std::int64_t dataset, std::string_view file, std::string_view path) {
  const hid_t d = dataset;
  hid_t space = H5Dget_space(d), type = H5Dget_type(d), dcpl = H5Dget_create_plist(d);
  const hssize_t points = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
  const std::size_t element = type < 0 ? 0 : H5Tget_size(type);
  const int filters = dcpl < 0 ? 0 : H5Pget_nfilters(dcpl);
  const hsize_t stored = H5Dget_storage_size(d);
  if (dcpl >= 0) H5Pclose(dcpl);
  if (type >= 0) H5Tclose(type);
  if (space >= 0) H5Sclose(space);
  if (points < 0 || element == 0)
    throw InputError(file, 0, fmt::format("cannot inspect HDF5 dataset {}", path));
  const long double declared = static_cast<long double>(points) * element;
  const long double allowed = static_cast<long double>(stored) * (filters > 0 ? 1100 : 1);
  if (declared > allowed)
    throw InputError(file, 0,
                     fmt::format("HDF5 dataset {} declares {} elements ({} bytes) but the file "
                                 "stores {} bytes of it (damaged or truncated file?)",
                                 path, points, static_cast<double>(declared), stored));
}

Object::Object(Object&& o) noexcept
    : id_(o.id_), file_(std::move(o.file_)), path_(std::move(o.path_)) {
  o.id_ = -1;
}

Object& Object::operator=(Object&& o) noexcept {
  if (this != &o) {
    close();
    id_ = o.id_;
    file_ = std::move(o.file_);
    path_ = std::move(o.path_);
    o.id_ = -1;
  }
  return *this;
}

Object::~Object() { close(); }

void Object::close() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      H5Fclose(id_);
      break;
    case H5I_GROUP:
      H5Gclose(id_);
      break;
    case H5I_DATASET:
      H5Dclose(id_);
      break;
    default:
      H5Oclose(id_);
      break;
  }
  id_ = -1;
}

std::string Node::child_path(std::string_view name) const { return join(path(), name); }

Node Node::create_group(std::string_view name) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t g = H5Gcreate2(id(), std::string(name).c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (g < 0) write_fail(file(), fmt::format("cannot create group {}", child_path(name)));
  return Node(g, file(), child_path(name));
}

Node Node::group(std::string_view name) const {
  if (!exists(name)) read_fail(file(), fmt::format("HDF5 group {} is missing", child_path(name)));
  hid_t g = H5Gopen2(id(), std::string(name).c_str(), H5P_DEFAULT);
  if (g < 0) read_fail(file(), fmt::format("{} is not an HDF5 group", child_path(name)));
  return Node(g, file(), child_path(name));
}

bool Node::same_object(std::string_view a, std::string_view b) const {
  H5O_info_t ia{}, ib{};
  if (!exists(a) || !exists(b)) return false;
  if (H5Oget_info_by_name2(id(), std::string(a).c_str(), &ia, H5O_INFO_BASIC, H5P_DEFAULT) < 0 ||
      H5Oget_info_by_name2(id(), std::string(b).c_str(), &ib, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
    return false;
  return ia.fileno == ib.fileno && ia.addr == ib.addr;
}

bool Node::exists(std::string_view name) const {
  // Check each path component (H5Lexists fails on a missing intermediate).
  std::string partial;
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t slash = name.find('/', start);
    if (slash == std::string_view::npos) slash = name.size();
    if (slash > start) {
      if (!partial.empty()) partial += '/';
      partial += std::string(name.substr(start, slash - start));
      if (H5Lexists(id(), partial.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    start = slash + 1;
  }
  return !partial.empty();
}

std::vector<std::string> Node::children() const {
  std::vector<std::string> out;
  H5Literate(
      id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &out);
  return out;
}

void Node::write(std::string_view name, std::span<const double> data,
                 const std::vector<std::uint64_t>& dims) {
  write_dataset(*this, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data, dims);
}
void Node::write(std::string_view name, std::span<const std::int64_t> data,
                 const std::vector<std::uint64_t>& dims) {
  write_dataset(*this, name, H5T_NATIVE_INT64, H5T_STD_I64LE, data, dims);
}
void Node::write(std::string_view name, std::span<const std::int32_t> data,
                 const std::vector<std::uint64_t>& dims) {
  write_dataset(*this, name, H5T_NATIVE_INT32, H5T_STD_I32LE, data, dims);
}
void Node::write(std::string_view name, std::span<const std::uint8_t> data,
                 const std::vector<std::uint64_t>& dims) {
  write_dataset(*this, name, H5T_NATIVE_UINT8, H5T_STD_U8LE, data, dims);
}

void Node::write_string(std::string_view name, std::string_view text) {
  hid_t type = vlen_string_type();
  hid_t space = H5Screate(H5S_SCALAR);
  const std::string nm(name), value(text);
  const char* ptr = value.c_str();
  hid_t d = H5Dcreate2(id(), nm.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = d < 0 ? -1 : H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &ptr);
  if (d >= 0) H5Dclose(d);
  H5Sclose(space);
  H5Tclose(type);
  if (st < 0) write_fail(file(), fmt::format("cannot write string dataset {}", child_path(name)));
}

std::vector<double> Node::read_doubles(std::string_view name,
                                       std::vector<std::uint64_t>* dims) const {
  return read_dataset<double>(*this, name, H5T_NATIVE_DOUBLE, dims);
}
std::vector<std::int64_t> Node::read_ints(std::string_view name,
                                          std::vector<std::uint64_t>* dims) const {
  return read_dataset<std::int64_t>(*this, name, H5T_NATIVE_INT64, dims);
}

std::string Node::read_string(std::string_view name) const {
  if (!exists(name)) read_fail(file(), fmt::format("HDF5 dataset {} is missing", child_path(name)));
  hid_t d = H5Dopen2(id(), std::string(name).c_str(), H5P_DEFAULT);
  hid_t ftype = H5Dget_type(d);
  std::string out;
  bool ok = H5Tget_class(ftype) == H5T_STRING;
  if (ok && H5Tis_variable_str(ftype) > 0) {
    hid_t type = vlen_string_type();
    char* ptr = nullptr;
    ok = H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &ptr) >= 0;
    if (ok && ptr) out = ptr;
    if (ptr) H5free_memory(ptr);
    H5Tclose(type);
  } else if (ok) {
    std::vector<char> buf(H5Tget_size(ftype) + 1, '\0');
    ok = H5Dread(d, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0;
    out = buf.data();
  }
  H5Tclose(ftype);
  H5Dclose(d);
  if (!ok) read_fail(file(), fmt::format("{} is not a string dataset", child_path(name)));
  return out;
}

void Node::attr(std::string_view name, std::string_view value, std::string_view on) {
  hid_t type = vlen_string_type();
  hid_t space = H5Screate(H5S_SCALAR);
  const std::string v(value);
  const char* ptr = v.c_str();
  write_attr_raw(*this, name, on, type, space, &ptr);
  H5Sclose(space);
  H5Tclose(type);
}

void Node::attr(std::string_view name, double value, std::string_view on) {
  hid_t space = H5Screate(H5S_SCALAR);
  write_attr_raw(*this, name, on, H5T_NATIVE_DOUBLE, space, &value);
  H5Sclose(space);
}

void Node::attr(std::string_view name, std::int64_t value, std::string_view on) {
  hid_t space = H5Screate(H5S_SCALAR);
  write_attr_raw(*this, name, on, H5T_NATIVE_INT64, space, &value);
  H5Sclose(space);
}

void Node::attr(std::string_view name, const std::vector<std::string>& values,
                std::string_view on) {
  hid_t type = vlen_string_type();
  hsize_t n = values.size();
  hid_t space = H5Screate_simple(1, &n, nullptr);
  std::vector<const char*> ptrs;
  for (const auto& s : values) ptrs.push_back(s.c_str());
  write_attr_raw(*this, name, on, type, space, ptrs.data());
  H5Sclose(space);
  H5Tclose(type);
}

void Node::attr(std::string_view name, const std::vector<std::int64_t>& values,
                std::string_view on) {
  hsize_t n = values.size();
  hid_t space = H5Screate_simple(1, &n, nullptr);
  write_attr_raw(*this, name, on, H5T_NATIVE_INT64, space, values.data());
  H5Sclose(space);
}

bool Node::has_attr(std::string_view name, std::string_view on) const {
  if (!on.empty() && !exists(on)) return false;
  Target t = target(*this, on, false);
  return H5Aexists(t.id, std::string(name).c_str()) > 0;
}

namespace {
hid_t open_attr(const Node& n, const Target& t, std::string_view name, std::string_view on) {
  hid_t a = H5Aexists(t.id, std::string(name).c_str()) > 0
                ? H5Aopen(t.id, std::string(name).c_str(), H5P_DEFAULT)
                : -1;
  if (a < 0)
    read_fail(n.file(), fmt::format("attribute {} of {} is missing", name,
                                    on.empty() ? n.path() : n.child_path(on)));
  return a;
}
}  // namespace

std::vector<std::string> Node::attr_strings(std::string_view name, std::string_view on) const {
  Target t = target(*this, on, false);
  hid_t a = open_attr(*this, t, name, on);
  hid_t ftype = H5Aget_type(a);
  hid_t space = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<std::string> out;
  bool ok = H5Tget_class(ftype) == H5T_STRING;
  if (ok && H5Tis_variable_str(ftype) > 0) {
    hid_t type = vlen_string_type();
    std::vector<char*> ptrs(static_cast<std::size_t>(n), nullptr);
    ok = H5Aread(a, type, ptrs.data()) >= 0;
    for (char* p : ptrs) {
      out.emplace_back(p ? p : "");
      if (p) H5free_memory(p);
    }
    H5Tclose(type);
  } else if (ok) {
    const std::size_t sz = H5Tget_size(ftype);
    std::vector<char> buf(sz * static_cast<std::size_t>(n) + 1, '\0');
    ok = H5Aread(a, ftype, buf.data()) >= 0;
    for (hssize_t k = 0; k < n; ++k) {
      const char* s = buf.data() + static_cast<std::size_t>(k) * sz;
      out.emplace_back(s, strnlen(s, sz));
    }
  }
  H5Sclose(space);
  H5Tclose(ftype);
  H5Aclose(a);
  if (!ok)
    read_fail(file(), fmt::format("attribute {} of {} is not a string", name,
                                  on.empty() ? path() : child_path(on)));
  return out;
}

std::string Node::attr_string(std::string_view name, std::string_view on) const {
  auto v = attr_strings(name, on);
  if (v.size() != 1)
    read_fail(file(), fmt::format("attribute {} of {} is not a single string", name,
                                  on.empty() ? path() : child_path(on)));
  return v[0];
}

std::vector<std::int64_t> Node::attr_ints(std::string_view name, std::string_view on) const {
  Target t = target(*this, on, false);
  hid_t a = open_attr(*this, t, name, on);
  hid_t space = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  hid_t ftype = H5Aget_type(a);
  const bool is_int = H5Tget_class(ftype) == H5T_INTEGER;
  std::vector<std::int64_t> out(static_cast<std::size_t>(n));
  bool ok = is_int && H5Aread(a, H5T_NATIVE_INT64, out.data()) >= 0;
  H5Tclose(ftype);
  H5Sclose(space);
  H5Aclose(a);
  if (!ok)
    read_fail(file(), fmt::format("attribute {} of {} is not an integer", name,
                                  on.empty() ? path() : child_path(on)));
  return out;
}

double Node::attr_double(std::string_view name, std::string_view on) const {
  Target t = target(*this, on, false);
  hid_t a = open_attr(*this, t, name, on);
  double v = 0;
  hid_t ftype = H5Aget_type(a);
  const auto cls = H5Tget_class(ftype);
  bool ok = (cls == H5T_FLOAT || cls == H5T_INTEGER) && H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0;
  H5Tclose(ftype);
  H5Aclose(a);
  if (!ok)
    read_fail(file(), fmt::format("attribute {} of {} is not a number", name,
                                  on.empty() ? path() : child_path(on)));
  return v;
}

Node create_file(const std::filesystem::path& path) {
  quiet_hdf5_errors();
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw Error(fmt::format("{}: cannot create HDF5 file", path.string()));
  return Node(f, path.string(), "/");
}

bool is_hdf5_file(const std::filesystem::path& path) {
  // Through open_input_file: a FIFO or device is "not HDF5" at once instead of a blocking read.
  std::optional<InputFile> in;
  try {
    in.emplace(open_input_file(path, "HDF5 file", std::numeric_limits<std::uint64_t>::max()));
  } catch (const InputError&) {
    return false;
  }
  char sig[8] = {};
  return ::pread(in->fd(), sig, 8, 0) == 8 && std::memcmp(sig, "\x89HDF\r\n\x1a\n", 8) == 0;
}

Node open_file(const std::filesystem::path& path) {
  quiet_hdf5_errors();
  if (!std::filesystem::exists(path)) throw InputError(path.string(), 0, "no such file");
  // Directories, FIFOs and devices get their own message (and no blocking read).
  open_input_file(path, "HDF5 file", std::numeric_limits<std::uint64_t>::max());
  if (!is_hdf5_file(path)) throw InputError(path.string(), 0, "not an HDF5 file");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(path.string(), 0, "cannot open HDF5 file (damaged or truncated?)");
  return Node(f, path.string(), "/");
}

}  // namespace delam::io::h5
