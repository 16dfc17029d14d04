#include "delam/coarse/vtk.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"

namespace delam::coarse {

std::vector<std::array<int, 3>> sheet_triangles(const scenario::SheetLattice& lat) {
  return scenario::lattice_triangles(lat, false);
}

namespace {

template <class T>
void put_little_endian(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(bytes[k], bytes[sizeof(T) - 1 - k]);
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

/// XML text of a title: no "--" (ends a comment), no control characters.
std::string comment_text(const std::string& title) {
  std::string out;
  for (char c : title.substr(0, 255)) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    if (c == '-' && !out.empty() && out.back() == '-') continue;
    out.push_back(c);
  }
  if (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

}  // namespace

void write_vtu(const std::filesystem::path& file, const System& sys,
               std::span<const std::array<int, 3>> tris, std::span<const double> trace,
               const std::string& title) {
  const auto& x = sys.state.x;
  const std::size_t n = x.size(), t = tris.size();
  if (trace.size() != n || sys.ids.size() != n)
    throw Error(fmt::format("{}: {} stress values and {} ids for {} points", file.string(),
                            trace.size(), sys.ids.size(), n));
  // Appended blocks, each a UInt64 byte count and the data; offsets count from the '_'.
  struct Block {
    const char* xml;
    std::uint64_t bytes;
  };
  const Block blocks[] = {
      {R"(<DataArray type="Float64" Name="height_A" format="appended" offset="{}"/>)", 8 * n},
      {R"(<DataArray type="Float64" Name="stress_trace_GPa" format="appended" offset="{}"/>)",
       8 * n},
      {R"(<DataArray type="Int64" Name="id" format="appended" offset="{}"/>)", 8 * n},
      {R"(<DataArray type="Float64" Name="Points" NumberOfComponents="3" format="appended" offset="{}"/>)",
       24 * n},
      {R"(<DataArray type="Int64" Name="connectivity" format="appended" offset="{}"/>)", 24 * t},
      {R"(<DataArray type="Int64" Name="offsets" format="appended" offset="{}"/>)", 8 * t},
      {R"(<DataArray type="UInt8" Name="types" format="appended" offset="{}"/>)", t},
  };
  std::string xml[7];
  std::uint64_t offset = 0, total = 0;
  for (int k = 0; k < 7; ++k) {
    xml[k] = fmt::format(fmt::runtime(blocks[k].xml), offset);
    offset += 8 + blocks[k].bytes;
  }
  total = offset;
  std::string out;
  out.reserve(total + 2048);
  out += "<?xml version=\"1.0\"?>\n";
  out += fmt::format("<!-- {} -->\n", comment_text(title));
  out +=
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n<UnstructuredGrid>\n";
  out += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, t);
  out += "<PointData Scalars=\"height_A\">\n" + xml[0] + "\n" + xml[1] + "\n" + xml[2] +
         "\n</PointData>\n";
  out += "<Points>\n" + xml[3] + "\n</Points>\n";
  out += "<Cells>\n" + xml[4] + "\n" + xml[5] + "\n" + xml[6] + "\n</Cells>\n";
  out += "</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  put_little_endian<std::uint64_t>(out, blocks[0].bytes);
  for (const Vec3& p : x) put_little_endian(out, p.z);
  put_little_endian<std::uint64_t>(out, blocks[1].bytes);
  for (double v : trace) put_little_endian(out, v);
  put_little_endian<std::uint64_t>(out, blocks[2].bytes);
  for (std::int64_t id : sys.ids) put_little_endian(out, id);
  put_little_endian<std::uint64_t>(out, blocks[3].bytes);
  for (const Vec3& p : x) {
    put_little_endian(out, p.x);
    put_little_endian(out, p.y);
    put_little_endian(out, p.z);
  }
  put_little_endian<std::uint64_t>(out, blocks[4].bytes);
  for (const auto& tri : tris)
    for (int v : tri) put_little_endian<std::int64_t>(out, v);
  put_little_endian<std::uint64_t>(out, blocks[5].bytes);
  for (std::size_t k = 0; k < t; ++k)
    put_little_endian<std::int64_t>(out, static_cast<std::int64_t>(3 * (k + 1)));
  put_little_endian<std::uint64_t>(out, blocks[6].bytes);
  out.append(t, static_cast<char>(5));  // VTK_TRIANGLE
  out += "\n</AppendedData>\n</VTKFile>\n";
  write_file_atomically(file, out);
}

}  // namespace delam::coarse
