#include "delam/io/vtu.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"

namespace delam::io {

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

std::size_t length_of(const VtuPointArray& a) {
  return std::visit([](auto s) { return s.size(); }, a.values);
}

}  // namespace

void write_vtu(const std::filesystem::path& file, const VtuMesh& mesh, const std::string& title) {
  if (mesh.points.size() % 3 != 0)
    throw Error(fmt::format("{}: {} point coordinates is not 3 per point", file.string(),
                            mesh.points.size()));
  const std::size_t n = mesh.points.size() / 3;
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell);
  if (k == 0 || mesh.connectivity.size() % k != 0)
    throw Error(fmt::format("{}: {} cell indices is not {} per cell", file.string(),
                            mesh.connectivity.size(), k));
  const std::size_t cells = mesh.connectivity.size() / k;
  for (const auto& a : mesh.point_data)
    if (length_of(a) != n)
      throw Error(
          fmt::format("{}: {} values of {} for {} points", file.string(), length_of(a), a.name, n));
  if (std::any_of(mesh.connectivity.begin(), mesh.connectivity.end(),
                  [n](std::int64_t v) { return v < 0 || static_cast<std::size_t>(v) >= n; }))
    throw Error(fmt::format("{}: a cell names a point outside 0..{}", file.string(), n));

  // Appended blocks, each a UInt64 byte count and the data; offsets count from the '_'.
  std::uint64_t offset = 0;
  auto block = [&offset](const std::string& head, std::uint64_t bytes) {
    std::string xml =
        fmt::format("<DataArray {} format=\"appended\" offset=\"{}\"/>", head, offset);
    offset += 8 + bytes;
    return xml;
  };
  std::string point_xml;
  for (const auto& a : mesh.point_data) {
    const bool real = std::holds_alternative<std::span<const double>>(a.values);
    point_xml +=
        block(fmt::format("type=\"{}\" Name=\"{}\"", real ? "Float64" : "Int64", a.name), 8 * n) +
        "\n";
  }
  const std::string points_xml =
      block("type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"", 24 * n);
  const std::string conn_xml =
      block("type=\"Int64\" Name=\"connectivity\"", 8 * mesh.connectivity.size());
  const std::string offsets_xml = block("type=\"Int64\" Name=\"offsets\"", 8 * cells);
  const std::string types_xml = block("type=\"UInt8\" Name=\"types\"", cells);

  std::string out;
  out.reserve(offset + 2048);
  out += "<?xml version=\"1.0\"?>\n";
  out += fmt::format("<!-- {} -->\n", comment_text(title));
  out +=
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n<UnstructuredGrid>\n";
  out += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, cells);
  out += mesh.point_data.empty()
             ? std::string("<PointData>\n")
             : fmt::format("<PointData Scalars=\"{}\">\n", mesh.point_data.front().name);
  out += point_xml + "</PointData>\n";
  out += "<Points>\n" + points_xml + "\n</Points>\n";
  out += "<Cells>\n" + conn_xml + "\n" + offsets_xml + "\n" + types_xml + "\n</Cells>\n";
  out += "</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  for (const auto& a : mesh.point_data) {
    put_little_endian<std::uint64_t>(out, 8 * n);
    std::visit(
        [&out](auto s) {
          for (auto v : s) put_little_endian(out, v);
        },
        a.values);
  }
  put_little_endian<std::uint64_t>(out, 24 * n);
  for (double v : mesh.points) put_little_endian(out, v);
  put_little_endian<std::uint64_t>(out, 8 * mesh.connectivity.size());
  for (std::int64_t v : mesh.connectivity) put_little_endian(out, v);
  put_little_endian<std::uint64_t>(out, 8 * cells);
  for (std::size_t c = 0; c < cells; ++c)
    put_little_endian<std::int64_t>(out, static_cast<std::int64_t>(k * (c + 1)));
  put_little_endian<std::uint64_t>(out, cells);
  out.append(cells, static_cast<char>(mesh.cell_type));
  out += "\n</AppendedData>\n</VTKFile>\n";
  write_file_atomically(file, out);
}

}  // namespace delam::io
