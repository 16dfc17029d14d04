#include "delam/coarse/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {
namespace {

constexpr char kMagic[8] = {'D', 'E', 'L', 'A', 'M', 'C', 'K', 'P'};

struct Writer {
  std::string out;
  template <class T>
  void put(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    out.append(s);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  const std::string& in;
  std::size_t pos = 0;
  std::string file;
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(file, 0, fmt::format("corrupted checkpoint: {}", why));
  }
  template <class T>
  T get() {
    if (pos + sizeof(T) > in.size()) fail("truncated");
    T v;
    std::memcpy(&v, in.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > in.size() - pos) fail("truncated string");
    std::string s = in.substr(pos, n);
    pos += n;
    return s;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > (in.size() - pos) / sizeof(T)) fail("truncated array");
    std::vector<T> v(n);
    // No memcpy for an empty array: v.data() may be null, and memcpy(nullptr, ..., 0) is
    // undefined behaviour (UBSan, DELAM_SANITIZE=ON).
    if (n > 0) std::memcpy(v.data(), in.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
    return v;
  }
};

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.put<std::uint32_t>(Checkpoint::kVersion);
  w.put(c.scenario_hash);
  w.put_string(c.integrator);
  w.put_string(c.phase);
  w.put(c.step);
  w.put(c.chunks);
  w.put(c.last_max_displacement);
  w.put(c.elapsed_seconds);
  w.put_vector(c.scalars);
  w.put_vector(c.x);
  w.put_vector(c.v);
  w.put(c.trajectory_bytes);
  const std::uint64_t sum = scenario::fnv1a64(w.out);
  w.put(sum);
  write_file_atomically(file, w.out);
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  const std::string data = read_input_file(file, "delam checkpoint", kMaxCheckpointBytes);
  Reader r{data, 0, file.string()};
  if (data.size() < sizeof kMagic + 12 || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    r.fail("not a delam checkpoint (bad magic)");
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + data.size() - sizeof stored, sizeof stored);
  if (scenario::fnv1a64(std::string_view(data).substr(0, data.size() - sizeof stored)) != stored)
    r.fail("checksum mismatch");
  r.pos = sizeof kMagic;
  const auto version = r.get<std::uint32_t>();
  if (version != Checkpoint::kVersion)
    throw InputError(file.string(), 0,
                     fmt::format("checkpoint format version {} is not supported (this delam "
                                 "reads {})",
                                 version, Checkpoint::kVersion));
  Checkpoint c;
  c.scenario_hash = r.get<std::uint64_t>();
  c.integrator = r.get_string();
  c.phase = r.get_string();
  c.step = r.get<std::int64_t>();
  c.chunks = r.get<std::int64_t>();
  c.last_max_displacement = r.get<double>();
  c.elapsed_seconds = r.get<double>();
  c.scalars = r.get_vector<double>();
  c.x = r.get_vector<Vec3>();
  c.v = r.get_vector<Vec3>();
  c.trajectory_bytes = r.get<std::int64_t>();
  if (c.x.size() != c.v.size()) r.fail("positions and velocities differ in length");
  return c;
}

void check_checkpoint_matches(const Checkpoint& c, const std::filesystem::path& file,
                              std::uint64_t scenario_hash, std::string_view integrator,
                              std::size_t particles) {
  if (c.scenario_hash != scenario_hash)
    throw InputError(file.string(), 0,
                     "the checkpoint belongs to another scenario (its input hash differs)");
  if (c.integrator != integrator)
    throw InputError(file.string(), 0,
                     fmt::format("the checkpoint is of a --integrator {} run, not {}", c.integrator,
                                 integrator));
  if (c.x.size() != particles)
    throw InputError(file.string(), 0,
                     fmt::format("corrupted checkpoint: {} particles, the scenario has {}",
                                 c.x.size(), particles));
}

}  // namespace delam::coarse
