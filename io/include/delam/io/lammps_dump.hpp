#pragma once
// LAMMPS text dumps ("dump custom" / "dump atom" layout): a writer, and a fast strict reader.
//
// The reader maps the file, indexes its frames by scanning only the header lines (atom lines are
// skipped with memchr), and parses the selected frame with std::from_chars. It accepts any column
// order, the optional "ITEM: UNITS" / "ITEM: TIME" items, orthogonal and triclinic boxes, and
// atoms in any order. Every malformed input (truncated frame, wrong column count, bad or
// non-finite number, missing coordinate columns, zero atoms, duplicate ids) is a
// delam::InputError "FILE:LINE: reason".
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "delam/common/vec3.hpp"

namespace delam::io {

/// Box of a dump frame. lo/hi are the box itself (for triclinic boxes: xlo xhi ylo yhi zlo zhi
/// of the parallelepiped, not the bounding box LAMMPS prints), tilt factors xy xz yz in A, and
/// the boundary flags LAMMPS prints ("pp", "mm", "fs", ...).
struct DumpBox {
  Vec3 lo, hi;
  double xy = 0, xz = 0, yz = 0;
  bool triclinic = false;
  std::array<std::string, 3> flags{"pp", "pp", "pp"};

  /// Edge vectors a = (Lx, 0, 0), b = (xy, Ly, 0), c = (xz, yz, Lz), A.
  Vec3 a() const { return {hi.x - lo.x, 0, 0}; }
  Vec3 b() const { return {xy, hi.y - lo.y, 0}; }
  Vec3 c() const { return {xz, yz, hi.z - lo.z}; }
  /// Periodic in dimension d (flag "pp").
  bool periodic(int d) const { return flags[static_cast<std::size_t>(d)] == "pp"; }
};

/// One frame: columns named as in "ITEM: ATOMS <names...>" without "id", values row-major
/// (atoms x columns), rows in file order.
struct DumpFrame {
  std::int64_t timestep = 0;
  DumpBox box;
  std::vector<std::string> columns;
  std::vector<std::int64_t> ids;  ///< the "id" column (written first by the writer)
  std::vector<double> values;     ///< ids.size() * columns.size()
  std::string file;               ///< source file (reader only), for messages
  int first_atom_line = 0;        ///< file line of the first atom row (reader only)
};

/// Append one frame in LAMMPS text dump format; "id" is written first, values with %.17g.
/// Triclinic boxes are written as LAMMPS does (bounding box + tilt factors).
void append_dump_frame(std::string& out, const DumpFrame& frame);

/// Where a frame starts in a dump file.
struct DumpFrameInfo {
  std::int64_t timestep = 0;
  std::int64_t atoms = 0;
  std::size_t offset = 0;  ///< byte offset of its "ITEM: TIMESTEP" line
  int line = 0;            ///< line number of that line
};

/// Index of every frame (header lines parsed and checked, atom lines counted but not parsed).
std::vector<DumpFrameInfo> scan_dump(const std::string& file);

struct DumpReadOptions {
  /// Frame index: 0 = first, -1 = last (default), -2 = second to last, ...
  std::int64_t frame = -1;
  /// Columns to keep (besides "id"); empty = all. A listed column missing from the file is an
  /// error. Unlisted columns are skipped without conversion (but still counted).
  std::vector<std::string> columns;
  /// Threads for parsing atom lines (1 = the calling thread only).
  int threads = 1;
};

/// Read one frame of a text dump (see DumpReadOptions).
DumpFrame read_dump_frame(const std::string& file, const DumpReadOptions& options = {});

/// Read every frame of a text dump.
std::vector<DumpFrame> read_dump(const std::string& file);

/// Column index by name, or -1.
int column_index(const DumpFrame& frame, std::string_view name);

/// Which coordinate columns positions were taken from.
enum class CoordinateStyle {
  unwrapped,         ///< xu yu zu
  wrapped_images,    ///< x y z + ix iy iz
  wrapped,           ///< x y z
  scaled_unwrapped,  ///< xsu ysu zsu
  scaled_images,     ///< xs ys zs + ix iy iz
  scaled,            ///< xs ys zs
};
const char* to_string(CoordinateStyle style);

/// Cartesian positions of a frame, sorted by atom id.
struct DumpPositions {
  std::vector<std::int64_t> ids;
  std::vector<Vec3> x;  ///< A; unwrapped unless style is wrapped/scaled
  std::vector<std::size_t>
      rows;  ///< row of each atom in the frame (file line = first_atom_line + row)
  CoordinateStyle style = CoordinateStyle::wrapped;
};

/// Positions in A from the best coordinate columns present, in this order of preference:
/// xu, x + images, x, xsu, xs + images, xs. Scaled coordinates are mapped through the box
/// (x = lo + s_a a + s_b b + s_c c), images add n_a a + n_b b + n_c c. Throws InputError when no
/// complete coordinate triple is present or two rows carry the same id.
DumpPositions dump_positions(const DumpFrame& frame);

/// The values of one column reordered like `positions` (sorted by id); empty if absent.
std::vector<double> dump_column_sorted(const DumpFrame& frame, const DumpPositions& positions,
                                       std::string_view name);

}  // namespace delam::io
