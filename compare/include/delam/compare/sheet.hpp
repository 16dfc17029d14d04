#pragma once
// A sheet as the comparison layer sees it: atom ids, positions in the scenario frame, optional
// per-atom stress, and where they came from. Loaded from a delam run directory (run.json) or
// from a raw LAMMPS dump / LAMMPS data file / delam H5MD file plus a scenario.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "delam/common/vec3.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::compare {

/// Which kind of sheet a run holds: the coarse lattice (triangular, a = coarse.lattice), an
/// atomistic graphene sheet, or the scalar model's square lattice (a = scalar.lattice_nm).
enum class SheetKind { coarse, atomistic, scalar };

struct SheetState {
  std::string label;   ///< name used in reports (run directory or file stem)
  std::string source;  ///< file the positions were read from
  std::string model;   ///< "coarse", "coarse-lammps", "atomistic-A", "atomistic-B", "scalar", or a
                       ///< user value
  SheetKind kind = SheetKind::coarse;
  std::int64_t step = 0;
  std::string coordinates;        ///< which columns positions came from (dumps), e.g. "xu yu zu"
  std::vector<std::int64_t> ids;  ///< sorted ascending
  std::vector<Vec3> x;            ///< A, scenario frame
  std::vector<int> lines;         ///< source line of each atom (0 when unknown)
  /// LAMMPS stress/atom per atom, bar*A^3, order xx yy zz xy xz yz; empty when absent.
  std::vector<std::array<double, 6>> stress;
  double atom_volume_A3 = 0;     ///< per-atom volume that turns stress/atom into a stress
  std::string atom_volume_note;  ///< how atom_volume_A3 was chosen
  bool periodic = false;         ///< in-plane periodic (scenario boundary)
  double box_lo_x = 0, box_lo_y = 0, box_lx = 0, box_ly = 0;  ///< periodic cell, A
  std::vector<std::string> notes;  ///< choices made while loading (type selection, ...)
  /// In-plane reference (start) positions for edge contraction and centroid drift: the coarse
  /// lattice, or a run directory's start_data / initial_data; empty when unknown.
  std::vector<Vec3> reference;
  std::string reference_source;
};

/// Graphene: area per atom (3 sqrt(3)/4) a_cc^2 with a_cc = 1.42 A, times the interlayer
/// thickness 3.35 A (the conventional graphene thickness): the per-atom volume for atomistic
/// stress/atom. docs/compare.md discusses the choice.
inline constexpr double kGrapheneAreaPerAtom_A2 = 2.6193;
inline constexpr double kGrapheneThickness_A = 3.35;

struct LoadOptions {
  std::filesystem::path scenario;  ///< overrides the run directory's scenario.toml
  std::int64_t frame = -1;         ///< dump / H5MD frame (0 first, -1 last)
  std::string model;             ///< overrides run.json's model; required to be known for raw files
  std::vector<int> sheet_types;  ///< atom types that form the sheet (empty: automatic)
  std::string label;             ///< overrides the report label
  int threads = 1;               ///< dump parsing threads
  /// Measure a run directory whose run.json says "running" or "failed" (noted in the output).
  bool allow_incomplete = false;
};

/// Throws delam::Error "KEY = VALUE: unknown model (known: ...)" unless `model` is empty or the
/// run_id or alias of an entry of the model registry (scenario::kModels: "coarse",
/// "coarse-lammps", "atomistic-A" or "A", "atomistic-B" or "B", "scalar"); `where` prefixes the
/// message (a file, or empty for a command-line option).
void check_model_name(const std::string& where, const std::string& key, const std::string& model);

/// A report label becomes a directory/group/column name: 1-64 characters of [A-Za-z0-9._+-],
/// not starting with '.' or '-'. Throws delam::Error naming `key` and the value otherwise.
void check_label(const std::string& key, const std::string& label);

/// `relative` (a path read from DIR/run.json under `key`) resolved inside `run_dir`: refused
/// (delam::InputError naming run.json, the key and the value) when it is absolute, climbs out
/// with "..", or resolves through a symlink to a place outside the run directory.
std::filesystem::path confined_run_path(const std::filesystem::path& run_dir,
                                        const std::string& key, const std::string& relative);

struct LoadedRun {
  scenario::Scenario scenario;
  SheetState sheet;
  std::filesystem::path run_dir;  ///< empty for raw files
};

/// Load a run. A directory must carry run.json (format delam-run v1) with a known model and a
/// status other than "running"/"failed" (unless options.allow_incomplete); every path it names
/// is confined to the directory (confined_run_path); its outputs are tried in the order
/// final_dump, final_h5md, h5md, trajectory_h5md, final_data. A file is recognised by
/// content (HDF5 signature, "ITEM:" dump header, else a LAMMPS data file) and needs
/// options.scenario. Coarse runs must match the scenario's lattice (count, ids 1..N, every
/// particle near its lattice site); every run must keep its atoms out of the scenario's
/// nanoparticles. Mismatches are delam::InputError naming the file and line.
LoadedRun load_run(const std::filesystem::path& run, const LoadOptions& options);

/// Per-atom volume of the coarse model (paper Appendix A): stress_area x layer_thickness x n.
double coarse_atom_volume(const scenario::Scenario& s);

}  // namespace delam::compare
