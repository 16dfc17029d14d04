#include "delam/io/lammps_data.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <unordered_set>

#include "delam/common/error.hpp"
#include "delam/common/format.hpp"
#include "delam/io/mapped_file.hpp"
#include "delam/io/text_scan.hpp"

namespace delam::io {

const char* to_string(AtomStyle style) {
  switch (style) {
    case AtomStyle::atomic:
      return "atomic";
    case AtomStyle::molecular:
      return "molecular";
    case AtomStyle::full:
      return "full";
  }
  return "?";
}

namespace {

struct Parser {
  std::string file;
  LineCursor cursor;
  std::vector<std::string_view> fields;
  std::string_view line;

  [[noreturn]] void fail(std::string_view reason) const {
    throw InputError(file, cursor.line_number(), reason);
  }
  bool next_nonblank() {
    while (cursor.next(line)) {
      split_fields(line, fields);
      if (!fields.empty()) return true;
    }
    return false;
  }
  std::int64_t integer(std::size_t i, std::string_view what) const {
    std::int64_t v;
    if (i >= fields.size() || !parse_int(fields[i], v))
      fail(fmt::format("expected an integer {} in \"{}\"", what, trim(line)));
    return v;
  }
  /// "N <kind> types": 0..kMaxAtomTypes (per-type arrays are sized by it).
  int type_count() const {
    const std::int64_t n = integer(0, "type count");
    if (n < 0 || n > kMaxAtomTypes)
      fail(fmt::format("type count {} is outside 0..{} (\"{}\")", n, kMaxAtomTypes, trim(line)));
    return static_cast<int>(n);
  }
  double number(std::size_t i, std::string_view what) const {
    double v;
    if (i >= fields.size() || !parse_double(fields[i], v) || !std::isfinite(v))
      fail(fmt::format("expected a finite number {} in \"{}\"", what, trim(line)));
    return v;
  }
};

bool ends_with_words(const std::vector<std::string_view>& f,
                     std::initializer_list<std::string_view> words) {
  if (f.size() < words.size()) return false;
  std::size_t k = f.size() - words.size();
  for (auto w : words)
    if (f[k++] != w) return false;
  return true;
}

// Section header text without the trailing comment ("Atoms # full" -> "Atoms").
std::string section_name(std::string_view line) {
  if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  return std::string(trim(line));
}

std::string style_comment(std::string_view line) {
  auto hash = line.find('#');
  if (hash == std::string_view::npos) return {};
  return std::string(trim(line.substr(hash + 1)));
}

}  // namespace

Vec3 unwrapped_position(const DataBox& box, const DataAtom& a) {
  const Vec3 A{box.hi.x - box.lo.x, 0, 0}, B{box.xy, box.hi.y - box.lo.y, 0},
      C{box.xz, box.yz, box.hi.z - box.lo.z};
  return a.x + static_cast<double>(a.image[0]) * A + static_cast<double>(a.image[1]) * B +
         static_cast<double>(a.image[2]) * C;
}

namespace {

/// The header's counts and where they were (for messages): atoms, bonds, impropers (the other
/// counts go to LammpsData directly); found_section: the header ended at a section keyword
/// (p.line holds it).
struct DataHeader {
  std::int64_t natoms = -1, nbonds = 0, nimpropers = 0;
  int box_line[3] = {0, 0, 0};
  int count_line = 0, types_line = 0;
  bool have_box = false;  ///< all three of the xlo xhi / ylo yhi / zlo zhi lines
  bool found_section = false;
};

/// Reads the header lines ("<numbers> keyword": counts, type counts, box bounds and tilt) into
/// d and the returned DataHeader, up to the first other line.
DataHeader read_header(Parser& p, LammpsData& d) {
  DataHeader h;
  bool have_x = false, have_y = false, have_z = false;
  // Header: until the first line that is not "<numbers> keyword".
  while (p.next_nonblank()) {
    const auto& f = p.fields;
    if (ends_with_words(f, {"atoms"})) {
      h.natoms = p.integer(0, "atom count");
      h.count_line = p.cursor.line_number();
    } else if (ends_with_words(f, {"bonds"}))
      h.nbonds = p.integer(0, "bond count");
    else if (ends_with_words(f, {"angles"}))
      d.angles = p.integer(0, "angle count");
    else if (ends_with_words(f, {"dihedrals"}))
      d.dihedrals = p.integer(0, "dihedral count");
    else if (ends_with_words(f, {"impropers"}))
      h.nimpropers = p.integer(0, "improper count");
    else if (ends_with_words(f, {"atom", "types"})) {
      d.atom_types = p.type_count();
      h.types_line = p.cursor.line_number();
    } else if (ends_with_words(f, {"bond", "types"}))
      d.bond_types = p.type_count();
    else if (ends_with_words(f, {"angle", "types"}))
      d.angle_types = p.type_count();
    else if (ends_with_words(f, {"dihedral", "types"}))
      d.dihedral_types = p.type_count();
    else if (ends_with_words(f, {"improper", "types"}))
      d.improper_types = p.type_count();
    else if (f.size() >= 3 && f[1] == "extra")
      continue;  // "N extra bond per atom" etc.
    else if (f.size() == 4 && f[2] == "xlo" && f[3] == "xhi") {
      d.box.lo.x = p.number(0, "xlo");
      d.box.hi.x = p.number(1, "xhi");
      have_x = true;
      h.box_line[0] = p.cursor.line_number();
    } else if (f.size() == 4 && f[2] == "ylo" && f[3] == "yhi") {
      d.box.lo.y = p.number(0, "ylo");
      d.box.hi.y = p.number(1, "yhi");
      have_y = true;
      h.box_line[1] = p.cursor.line_number();
    } else if (f.size() == 4 && f[2] == "zlo" && f[3] == "zhi") {
      d.box.lo.z = p.number(0, "zlo");
      d.box.hi.z = p.number(1, "zhi");
      have_z = true;
      h.box_line[2] = p.cursor.line_number();
    } else if (f.size() == 6 && f[3] == "xy" && f[4] == "xz" && f[5] == "yz") {
      d.box.xy = p.number(0, "xy");
      d.box.xz = p.number(1, "xz");
      d.box.yz = p.number(2, "yz");
      d.box.triclinic = true;
    } else {
      h.found_section = true;  // a section keyword
      break;
    }
  }
  h.have_box = have_x && have_y && have_z;
  return h;
}

/// Refuses a header without an atom count, box lines or atom types, a box of zero or negative
/// extent, and counts the file (file_bytes long) cannot hold, before anything is allocated for
/// them.
void check_header(const Parser& p, const DataHeader& h, const LammpsData& d,
                  std::size_t file_bytes) {
  if (h.natoms < 0) p.fail("header has no \"N atoms\" line (not a LAMMPS data file?)");
  if (!h.have_box) p.fail("header lacks the xlo xhi / ylo yhi / zlo zhi box lines");
  if (d.atom_types < 1)
    throw InputError(p.file, h.types_line, "header: atom types must be at least 1");
  // A box of zero or negative extent has no volume to hold atoms (LAMMPS refuses it too).
  const double lo[3] = {d.box.lo.x, d.box.lo.y, d.box.lo.z},
               hi[3] = {d.box.hi.x, d.box.hi.y, d.box.hi.z};
  for (int k = 0; k < 3; ++k)
    if (!(hi[k] > lo[k]))
      throw InputError(
          p.file, h.box_line[k], fmt::format("{0}lo {0}hi", "xyz"[k]),
          fmt::format("{} {}", lo[k], hi[k]),
          fmt::format("the box has {} extent along {} ({}hi must exceed {}lo)",
                      hi[k] == lo[k] ? "zero" : "negative", "xyz"[k], "xyz"[k], "xyz"[k]));
  // Every declared row takes at least two bytes per column (a digit and a separator): a count
  // the file cannot hold is refused before anything is allocated for it.
  auto fits = [&](std::int64_t count, int columns, const char* what, int line) {
    const auto room =
        static_cast<std::int64_t>(file_bytes / (2 * static_cast<std::size_t>(columns)));
    if (count < 0)
      throw InputError(p.file, line, fmt::format("header: negative {} count {}", what, count));
    if (count > room)
      throw InputError(
          p.file, line,
          fmt::format("header declares {} {}, but the {}-byte file can hold at most {} "
                      "such lines (truncated or damaged file?)",
                      count, what, file_bytes, room));
  };
  fits(h.natoms, 5, "atoms", h.count_line);
  fits(h.nbonds, 4, "bonds", 0);
  fits(h.nimpropers, 6, "impropers", 0);
  fits(d.angles, 5, "angles", 0);
  fits(d.dihedrals, 6, "dihedrals", 0);
}

/// Reads the `count` data lines of section `name`, calling handle() with each in p (fields
/// split); fails when the file ends first or a keyword line comes early.
template <class Handle>
void read_lines(Parser& p, const std::string& name, std::int64_t count, Handle&& handle) {
  for (std::int64_t k = 0; k < count; ++k) {
    if (!p.next_nonblank())
      p.fail(fmt::format("file ends inside the {} section ({} of {} lines read)", name, k, count));
    if (!p.fields.empty() && std::isalpha(static_cast<unsigned char>(p.fields[0][0])))
      p.fail(fmt::format("the {} section has {} lines where the header promises {} (found \"{}\")",
                         name, k, count, trim(p.line)));
    handle();
  }
}

/// The Atoms section (p.line is its keyword line): the atom style from its comment, else from
/// the column count (5/8 atomic, 6/9 molecular, 7/10 full; +3 = image flags); ids positive and
/// unique (collected in ids), types in 1..atom_types. Positions A.
void read_atoms(Parser& p, const DataHeader& h, LammpsData& d,
                std::unordered_set<std::int64_t>& ids) {
  std::string comment = style_comment(p.line);
  std::optional<AtomStyle> style;
  if (comment == "atomic")
    style = AtomStyle::atomic;
  else if (comment == "molecular")
    style = AtomStyle::molecular;
  else if (comment == "full")
    style = AtomStyle::full;
  else if (!comment.empty())
    p.fail(fmt::format(
        "Atoms section: unsupported atom style \"{}\" (delam reads atomic, molecular, full)",
        comment));
  d.atoms.reserve(static_cast<std::size_t>(h.natoms));
  read_lines(p, "Atoms", h.natoms, [&] {
    const std::size_t n = p.fields.size();
    if (!style) {
      // Column counts are unambiguous: 5/8 atomic, 6/9 molecular, 7/10 full.
      if (n == 5 || n == 8)
        style = AtomStyle::atomic;
      else if (n == 6 || n == 9)
        style = AtomStyle::molecular;
      else if (n == 7 || n == 10)
        style = AtomStyle::full;
      else
        p.fail(fmt::format("Atoms: {} columns match no supported atom style", n));
    }
    std::size_t base = *style == AtomStyle::atomic ? 5 : *style == AtomStyle::molecular ? 6 : 7;
    if (n != base && n != base + 3)
      p.fail(fmt::format("Atoms: expected {} or {} columns for atom style {}, found {}", base,
                         base + 3, to_string(*style), n));
    DataAtom a;
    a.line = p.cursor.line_number();
    std::size_t c = 0;
    a.id = p.integer(c++, "atom id");
    if (*style != AtomStyle::atomic) a.molecule = p.integer(c++, "molecule id");
    a.type = static_cast<int>(p.integer(c++, "atom type"));
    if (*style == AtomStyle::full) a.charge = p.number(c++, "charge");
    a.x = {p.number(c, "x"), p.number(c + 1, "y"), p.number(c + 2, "z")};
    c += 3;
    if (n == base + 3)
      for (int k = 0; k < 3; ++k) a.image[k] = static_cast<int>(p.integer(c++, "image flag"));
    if (a.id < 1) p.fail(fmt::format("Atoms: atom id {} must be positive", a.id));
    if (a.type < 1 || a.type > d.atom_types)
      p.fail(fmt::format("Atoms: atom type {} out of range 1..{}", a.type, d.atom_types));
    if (!ids.insert(a.id).second) p.fail(fmt::format("Atoms: duplicate atom id {}", a.id));
    d.atoms.push_back(a);
  });
  d.style = style.value_or(AtomStyle::molecular);
}

/// Refuses sections the header promises but the file lacks, a file of zero atoms, and bonds,
/// impropers and velocity lines that name atoms not in the Atoms section.
void check_references(const Parser& p, const DataHeader& h, const LammpsData& d,
                      const std::unordered_set<std::int64_t>& ids, bool have_atoms,
                      bool have_velocities) {
  if (!have_atoms && h.natoms > 0)
    p.fail(fmt::format("no Atoms section (header says {} atoms)", h.natoms));
  if (h.natoms == 0) throw InputError(p.file, 0, "data file has zero atoms");
  if (h.nbonds > 0 && d.bonds.empty())
    p.fail(fmt::format("no Bonds section (header says {} bonds)", h.nbonds));
  if (h.nimpropers > 0 && d.impropers.empty())
    p.fail(fmt::format("no Impropers section (header says {} impropers)", h.nimpropers));
  auto check_atom = [&](std::int64_t id, const char* what, std::size_t index) {
    if (!ids.count(id))
      throw InputError(p.file, 0,
                       fmt::format("{} {} names atom {}, which is not in the Atoms section", what,
                                   index + 1, id));
  };
  for (std::size_t i = 0; i < d.bonds.size(); ++i)
    for (auto id : d.bonds[i].atoms) check_atom(id, "bond", i);
  for (std::size_t i = 0; i < d.impropers.size(); ++i)
    for (auto id : d.impropers[i].atoms) check_atom(id, "improper", i);
  if (have_velocities)
    for (std::size_t i = 0; i < d.velocities.size(); ++i)
      check_atom(d.velocities[i].first, "velocity line", i);
}

}  // namespace

LammpsData read_lammps_data(const std::filesystem::path& path) {
  const MappedFile map(path, "LAMMPS data file", kMaxDataFileBytes);
  const std::string_view text = map.text();

  Parser p{path.string(), LineCursor(text), {}, {}};
  LammpsData d;
  if (!p.cursor.next(p.line)) p.fail("empty file (not a LAMMPS data file)");
  d.title = std::string(trim(p.line));
  const DataHeader h = read_header(p, d);
  check_header(p, h, d, text.size());
  d.masses.assign(static_cast<std::size_t>(d.atom_types), 0.0);

  std::unordered_set<std::int64_t> ids;
  bool have_atoms = false, have_velocities = false;
  bool at_section = h.found_section;
  while (at_section || p.next_nonblank()) {
    at_section = false;
    std::string name = section_name(p.line);
    int section_line = p.cursor.line_number();
    if (name == "Masses") {
      read_lines(p, name, d.atom_types, [&] {
        std::int64_t t = p.integer(0, "atom type");
        if (t < 1 || t > d.atom_types)
          p.fail(fmt::format("Masses: atom type {} out of range 1..{}", t, d.atom_types));
        d.masses[static_cast<std::size_t>(t - 1)] = p.number(1, "mass");
      });
    } else if (name == "Atoms") {
      have_atoms = true;
      read_atoms(p, h, d, ids);
    } else if (name == "Velocities") {
      have_velocities = true;
      d.velocities.reserve(static_cast<std::size_t>(h.natoms));
      read_lines(p, name, h.natoms, [&] {
        std::int64_t id = p.integer(0, "atom id");
        d.velocities.emplace_back(id,
                                  Vec3{p.number(1, "vx"), p.number(2, "vy"), p.number(3, "vz")});
      });
    } else if (name == "Bonds") {
      d.bonds.reserve(static_cast<std::size_t>(h.nbonds));
      read_lines(p, name, h.nbonds, [&] {
        if (p.fields.size() != 4) p.fail("Bonds: expected \"id type atom1 atom2\"");
        DataBond b{static_cast<int>(p.integer(1, "bond type")),
                   {p.integer(2, "atom id"), p.integer(3, "atom id")}};
        if (b.type < 1 || b.type > d.bond_types)
          p.fail(fmt::format("Bonds: bond type {} out of range 1..{}", b.type, d.bond_types));
        d.bonds.push_back(b);
      });
    } else if (name == "Impropers") {
      d.impropers.reserve(static_cast<std::size_t>(h.nimpropers));
      read_lines(p, name, h.nimpropers, [&] {
        if (p.fields.size() != 6) p.fail("Impropers: expected \"id type atom1 atom2 atom3 atom4\"");
        DataImproper q{static_cast<int>(p.integer(1, "improper type")),
                       {p.integer(2, "atom id"), p.integer(3, "atom id"), p.integer(4, "atom id"),
                        p.integer(5, "atom id")}};
        if (q.type < 1 || q.type > d.improper_types)
          p.fail(fmt::format("Impropers: improper type {} out of range 1..{}", q.type,
                             d.improper_types));
        d.impropers.push_back(q);
      });
    } else if (name == "Angles") {
      read_lines(p, name, d.angles, [] {});
    } else if (name == "Dihedrals") {
      read_lines(p, name, d.dihedrals, [] {});
    } else if (name == "Pair Coeffs") {
      read_lines(p, name, d.atom_types, [] {});
    } else if (name == "PairIJ Coeffs") {
      read_lines(p, name, static_cast<std::int64_t>(d.atom_types) * (d.atom_types + 1) / 2, [] {});
    } else if (name == "Bond Coeffs") {
      read_lines(p, name, d.bond_types, [] {});
    } else if (name == "Angle Coeffs" || name == "BondBond Coeffs" || name == "BondAngle Coeffs") {
      read_lines(p, name, d.angle_types, [] {});
    } else if (name == "Dihedral Coeffs" || name == "MiddleBondTorsion Coeffs" ||
               name == "EndBondTorsion Coeffs" || name == "AngleTorsion Coeffs" ||
               name == "AngleAngleTorsion Coeffs" || name == "BondBond13 Coeffs") {
      read_lines(p, name, d.dihedral_types, [] {});
    } else if (name == "Improper Coeffs" || name == "AngleAngle Coeffs") {
      read_lines(p, name, d.improper_types, [] {});
    } else {
      throw InputError(p.file, section_line,
                       fmt::format("unknown or misplaced line \"{}\"", trim(p.line)));
    }
  }

  check_references(p, h, d, ids, have_atoms, have_velocities);
  return d;
}

std::string format_lammps_data(const LammpsData& d) {
  fmt::memory_buffer out;
  auto put = [&]<class... A>(fmt::format_string<A...> fs, A&&... args) {
    append(out, fs, std::forward<A>(args)...);
  };
  put("{}\n\n", d.title);
  put("{} atoms\n{} atom types\n", d.atoms.size(), d.atom_types);
  if (d.style != AtomStyle::atomic) {
    put("{} bonds\n{} bond types\n", d.bonds.size(), d.bond_types);
    put("{} impropers\n{} improper types\n", d.impropers.size(), d.improper_types);
  }
  put("\n{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n", d.box.lo.x, d.box.hi.x, d.box.lo.y,
      d.box.hi.y, d.box.lo.z, d.box.hi.z);
  if (d.box.triclinic) put("{} {} {} xy xz yz\n", d.box.xy, d.box.xz, d.box.yz);
  if (!d.masses.empty()) {
    put("\nMasses\n\n");
    for (std::size_t t = 0; t < d.masses.size(); ++t) put("{} {}\n", t + 1, d.masses[t]);
  }
  put("\nAtoms # {}\n\n", to_string(d.style));
  for (const DataAtom& a : d.atoms) {
    put("{}", a.id);
    if (d.style != AtomStyle::atomic) put(" {}", a.molecule);
    put(" {}", a.type);
    if (d.style == AtomStyle::full) put(" {}", a.charge);
    put(" {} {} {} {} {} {}\n", a.x.x, a.x.y, a.x.z, a.image[0], a.image[1], a.image[2]);
  }
  if (!d.velocities.empty()) {
    put("\nVelocities\n\n");
    for (const auto& [id, v] : d.velocities) put("{} {} {} {}\n", id, v.x, v.y, v.z);
  }
  if (!d.bonds.empty()) {
    put("\nBonds\n\n");
    for (std::size_t i = 0; i < d.bonds.size(); ++i)
      put("{} {} {} {}\n", i + 1, d.bonds[i].type, d.bonds[i].atoms[0], d.bonds[i].atoms[1]);
  }
  if (!d.impropers.empty()) {
    put("\nImpropers\n\n");
    for (std::size_t i = 0; i < d.impropers.size(); ++i) {
      const auto& q = d.impropers[i];
      put("{} {} {} {} {} {}\n", i + 1, q.type, q.atoms[0], q.atoms[1], q.atoms[2], q.atoms[3]);
    }
  }
  return fmt::to_string(out);
}

}  // namespace delam::io
