#pragma once
// Writing LAMMPS text dumps ("dump custom" layout).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "delam/common/vec3.hpp"

namespace delam::io {

/// Box of a dump frame: bounds per dimension and the boundary flags LAMMPS prints ("pp", "mm").
struct DumpBox {
  Vec3 lo, hi;
  std::array<std::string, 3> flags{"pp", "pp", "pp"};
};

/// One frame: columns named as in "ITEM: ATOMS <names...>", values row-major (atoms x columns).
struct DumpFrame {
  std::int64_t timestep = 0;
  DumpBox box;
  std::vector<std::string> columns;
  std::vector<std::int64_t> ids;   ///< written as the first column "id"
  std::vector<double> values;      ///< ids.size() * columns.size()
};

/// Append one frame in LAMMPS text dump format; "id" is written first, values with %.17g.
void append_dump_frame(std::string& out, const DumpFrame& frame);

}  // namespace delam::io

namespace delam::io {

/// Read every frame of a LAMMPS text dump (any column order; orthogonal or triclinic bounds).
/// Throws delam::InputError (file:line) on truncated frames, bad numbers, or missing items.
std::vector<DumpFrame> read_dump(const std::string& file);

/// Column index by name, or -1.
int column_index(const DumpFrame& frame, std::string_view name);

}  // namespace delam::io
