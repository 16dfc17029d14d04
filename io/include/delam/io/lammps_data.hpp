#pragma once
// LAMMPS data files (read_data / write_data format), atom styles atomic, molecular and full.
// Reading is strict: counts, ids and topology references are checked and every error names the
// file and line.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "delam/common/vec3.hpp"

namespace delam::io {

enum class AtomStyle { atomic, molecular, full };
const char* to_string(AtomStyle style);

struct DataBox {
  Vec3 lo, hi;                    ///< A
  double xy = 0, xz = 0, yz = 0;  ///< tilt factors, A
  bool triclinic = false;
};

struct DataAtom {
  std::int64_t id = 0;
  std::int64_t molecule = 0;  ///< 0 for atomic
  int type = 1;
  double charge = 0;           ///< full only
  Vec3 x;                      ///< A, as written (wrapped when the box is periodic)
  std::array<int, 3> image{};  ///< image flags (0 when absent)
  int line = 0;                ///< line of the atom in the file (reader only, for messages)
};

struct DataBond {
  int type;
  std::int64_t atoms[2];
};
struct DataImproper {
  int type;
  std::int64_t atoms[4];
};

struct LammpsData {
  std::string title;  ///< first line of the file
  AtomStyle style = AtomStyle::molecular;
  DataBox box;
  int atom_types = 1, bond_types = 0, angle_types = 0, dihedral_types = 0, improper_types = 0;
  std::vector<double> masses;   ///< per type (index type-1), g/mol; 0 when not given
  std::vector<DataAtom> atoms;  ///< file order
  std::vector<std::pair<std::int64_t, Vec3>> velocities;  ///< (id, v), A/ps; empty if absent
  std::vector<DataBond> bonds;
  std::vector<DataImproper> impropers;
  std::int64_t angles = 0, dihedrals = 0;  ///< counted and checked, not kept
};

/// Most atom types a data file may declare (a header is refused before its per-type arrays are
/// allocated); LAMMPS inputs use a handful.
inline constexpr std::int64_t kMaxAtomTypes = 1000000;

/// Unwrapped position of an atom, A: x + ix a + iy b + iz c with the box edge vectors
/// a = (Lx, 0, 0), b = (xy, Ly, 0), c = (xz, yz, Lz).
Vec3 unwrapped_position(const DataBox& box, const DataAtom& atom);

/// Read a data file. Throws delam::InputError (file:line) on malformed content, duplicate atom
/// ids, counts that do not match the header or that the file is too small to hold, a box of zero
/// or negative extent, and topology naming a missing atom. The file must be a regular file of at
/// most delam::kMaxDataFileBytes.
LammpsData read_lammps_data(const std::filesystem::path& file);

/// Format a data file (write_data layout, "Atoms # style" comment, %.17g coordinates so that
/// LAMMPS reads back the very same doubles).
std::string format_lammps_data(const LammpsData& data);

}  // namespace delam::io
