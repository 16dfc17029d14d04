#pragma once
// The sheet as a triangle mesh for ParaView, VTK and meshio (VTK XML UnstructuredGrid, written by
// io::write_vtu; see delam/io/vtu.hpp for why .vtu).
#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "delam/coarse/model.hpp"

namespace delam::coarse {

/// Triangles of a sheet lattice (particle indices). Periodic sheets leave out the triangles that
/// cross a seam (their unwrapped corners are a box length apart).
std::vector<std::array<int, 3>> sheet_triangles(const scenario::SheetLattice& lattice);

/// Write the mesh, atomically: N points (positions, A), T triangle cells (VTK_TRIANGLE), and point
/// data `height_A` (z, A, N), `stress_trace_GPa` (N, one value per particle) and `id` (the LAMMPS
/// atom id of each point, Int64, N). `title` goes into an XML comment.
void write_vtu(const std::filesystem::path& file, const System& sys,
               std::span<const std::array<int, 3>> triangles,
               std::span<const double> stress_trace_GPa, const std::string& title);

}  // namespace delam::coarse
