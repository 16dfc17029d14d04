#include "delam/coarse/vtk.hpp"

#include <fmt/format.h>

#include <cstdint>

#include "delam/common/error.hpp"
#include "delam/io/vtu.hpp"

namespace delam::coarse {

std::vector<std::array<int, 3>> sheet_triangles(const scenario::SheetLattice& lat) {
  return scenario::lattice_triangles(lat, false);
}

void write_vtu(const std::filesystem::path& file, const System& sys,
               std::span<const std::array<int, 3>> tris, std::span<const double> trace,
               const std::string& title) {
  const auto& x = sys.state.x;
  const std::size_t n = x.size();
  if (trace.size() != n || sys.ids.size() != n)
    throw Error(fmt::format("{}: {} stress values and {} ids for {} points", file.string(),
                            trace.size(), sys.ids.size(), n));
  std::vector<double> points, height;
  points.reserve(3 * n);
  height.reserve(n);
  for (const Vec3& p : x) {
    points.insert(points.end(), {p.x, p.y, p.z});
    height.push_back(p.z);
  }
  std::vector<std::int64_t> connectivity;
  connectivity.reserve(3 * tris.size());
  for (const auto& tri : tris)
    for (int v : tri) connectivity.push_back(v);
  io::VtuMesh mesh;
  mesh.points = points;
  mesh.connectivity = connectivity;
  mesh.vertices_per_cell = 3;
  mesh.cell_type = 5;  // VTK_TRIANGLE
  mesh.point_data = {{"height_A", std::span<const double>(height)},
                     {"stress_trace_GPa", trace},
                     {"id", std::span<const std::int64_t>(sys.ids)}};
  io::write_vtu(file, mesh, title);
}

}  // namespace delam::coarse
