#pragma once
// A surface mesh for ParaView, VTK and meshio: VTK XML UnstructuredGrid (.vtu, file version 1.0,
// raw little-endian appended data, UInt64 block headers). Not PolyData (.vtp): Debian 12's meshio
// 5.0 reads .vtu but has no .vtp reader; not legacy .vtk: VTK's legacy reader returns only the
// first of several SCALARS and meshio refuses legacy POLYDATA.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace delam::io {

/// One point-data array of N values (Float64 or Int64 in the file).
struct VtuPointArray {
  std::string name;
  std::variant<std::span<const double>, std::span<const std::int64_t>> values;
};

/// A mesh of N points and C cells that all have the same vertex count.
struct VtuMesh {
  std::span<const double> points;              ///< 3 N coordinates, x y z per point (A)
  std::span<const std::int64_t> connectivity;  ///< C * vertices_per_cell point indices (0-based)
  int vertices_per_cell = 3;                   ///< 3 (triangles) or 4 (quads)
  std::uint8_t cell_type = 5;                  ///< VTK cell type: 5 VTK_TRIANGLE, 9 VTK_QUAD
  std::vector<VtuPointArray> point_data;       ///< each of N values; the first is the active one
};

/// Write `mesh` to `file` atomically (complete or absent). `title` goes into an XML comment
/// (control characters and "--" removed). Throws delam::Error when an array or the connectivity
/// has the wrong length or an index is out of range.
void write_vtu(const std::filesystem::path& file, const VtuMesh& mesh, const std::string& title);

}  // namespace delam::io
