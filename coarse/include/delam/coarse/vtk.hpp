#pragma once
// The sheet as a triangle mesh for ParaView: legacy VTK (version 3.0), binary, POLYDATA.
#include <array>
#include <filesystem>
#include <span>
#include <vector>

#include "delam/coarse/model.hpp"

namespace delam::coarse {

/// Triangles of a sheet lattice (particle indices). Periodic sheets leave out the triangles that
/// cross a seam (their unwrapped corners are a box length apart).
std::vector<std::array<int, 3>> sheet_triangles(const scenario::SheetLattice& lattice);

/// Write the mesh (points: positions in A; polygons: triangles) with point data `height_A`
/// (z, A) and `stress_trace_GPa` (one value per particle), atomically.
void write_vtk(const std::filesystem::path& file, const System& sys,
               std::span<const std::array<int, 3>> triangles,
               std::span<const double> stress_trace_GPa, const std::string& title);

}  // namespace delam::coarse
