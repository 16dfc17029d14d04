#include "delam/coarse/vtk.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>

#include "delam/common/atomic_output.hpp"

namespace delam::coarse {

std::vector<std::array<int, 3>> sheet_triangles(const scenario::SheetLattice& lat) {
  return scenario::lattice_triangles(lat, false);
}

namespace {

template <class T>
void put_big_endian(std::string& out, T value) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 8);
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::little)
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(bytes[k], bytes[sizeof(T) - 1 - k]);
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

}  // namespace

void write_vtk(const std::filesystem::path& file, const System& sys,
               std::span<const std::array<int, 3>> tris, std::span<const double> trace,
               const std::string& title) {
  const auto& x = sys.state.x;
  std::string out;
  out.reserve(x.size() * 48 + tris.size() * 16 + 256);
  out += "# vtk DataFile Version 3.0\n";
  std::string head = title.substr(0, 255);
  for (char& c : head)
    if (c == '\n') c = ' ';
  out += head + "\nBINARY\nDATASET POLYDATA\n";
  out += fmt::format("POINTS {} double\n", x.size());
  for (const Vec3& p : x) {
    put_big_endian(out, p.x);
    put_big_endian(out, p.y);
    put_big_endian(out, p.z);
  }
  out += fmt::format("\nPOLYGONS {} {}\n", tris.size(), 4 * tris.size());
  for (const auto& t : tris) {
    put_big_endian<std::int32_t>(out, 3);
    for (int v : t) put_big_endian<std::int32_t>(out, v);
  }
  out +=
      fmt::format("\nPOINT_DATA {}\nSCALARS height_A double 1\nLOOKUP_TABLE default\n", x.size());
  for (const Vec3& p : x) put_big_endian(out, p.z);
  out += "\nSCALARS stress_trace_GPa double 1\nLOOKUP_TABLE default\n";
  for (double v : trace) put_big_endian(out, v);
  out += "\n";
  write_file_atomically(file, out);
}

}  // namespace delam::coarse
