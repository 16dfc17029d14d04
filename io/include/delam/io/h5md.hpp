#pragma once
// delam's H5MD 1.1 files (trajectory + final state of a coarse run): layout in docs/h5md.md.
//
//   /h5md                       version = {1, 1}; author/name, creator/name + version
//   /particles/sheet/box        dimension = 3, boundary = {"none" x3} (open sheets) or
//                               {"periodic" x3} + edges (in-plane periodic sheets, z gets a
//                               vacuum period); delam_boundary = the true boundary
//   /particles/sheet/box/edges  time-dependent element: step, time (hard links to the position's,
//                               as H5MD 1.1 requires), value float64[F][3][3]
//                               (box matrix diag(Lx, Ly, Lz_vacuum), A; periodic sheets only)
//   /particles/sheet/id         int64[N]
//   /particles/sheet/position   step int64[F], time float64[F] (ps), value float64[F][N][3] (A)
//   /particles/sheet/velocity   (optional) same, A/ps ("Angstrom ps-1")
//   /particles/sheet/force      (optional) same, stored in kJ mol-1 Angstrom-1 (see append_force)
//   /particles/sheet/stress     step, time, value float64[F][N][6], bar A^3 (xx yy zz xy xz yz)
//   /observables/<name>         step, time, value float64[F]
//   /parameters/delam           format = "delam-h5md", format_version = 1, model, scenario, ...
//
// Files are written to "<path>.tmp-<pid>" and renamed to <path> by close(); a writer destroyed
// without close() removes its temporary, so a crashed run leaves no file that looks finished.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "delam/common/vec3.hpp"

namespace delam::io {

inline constexpr int kH5mdFormatVersion = 1;
/// 1 eV per particle in kJ/mol (CODATA 2018: e N_A / 1000).
inline constexpr double kEvToKjPerMol = 96.48533212331002;

struct H5mdBox {
  bool periodic_xy = false;  ///< in-plane periodic sheet
  double lx = 0, ly = 0;     ///< periodic box lengths, A (periodic only)
  /// z period written for periodic sheets, A: MDAnalysis reads only all-periodic or all-"none"
  /// boxes, and the model has no interaction along z, so a long vacuum period is equivalent.
  double lz_vacuum = 2000;
};

struct H5mdHeader {
  std::string creator_version;  ///< delam version
  std::string author = "delam";
  std::vector<std::int64_t> ids;  ///< one per particle (N = ids.size()), LAMMPS atom ids
  H5mdBox box;
  std::string scenario_toml;                 ///< the scenario's text
  std::string model = "coarse";              ///< run.json model name
  std::map<std::string, std::string> extra;  ///< free string attributes of /parameters/delam
};

/// Appends frames to a new H5MD file (see the header comment for the layout). Not thread-safe.
class H5mdWriter {
 public:
  H5mdWriter(std::filesystem::path path, const H5mdHeader& header);
  ~H5mdWriter();
  H5mdWriter(const H5mdWriter&) = delete;
  H5mdWriter& operator=(const H5mdWriter&) = delete;

  /// One trajectory frame: x[N] positions in A (unwrapped), at `step` and `time_ps`.
  /// For periodic sheets the box edges get a frame too.
  void append_position(std::int64_t step, double time_ps, const Vec3* x);
  void append_velocity(std::int64_t step, double time_ps, const Vec3* v);  ///< A/ps
  /// Forces given in eV/A; stored in kJ mol-1 Angstrom-1 (x kEvToKjPerMol) because MDAnalysis'
  /// H5MDReader cannot open a file whose force unit it does not know, and it knows no eV.
  void append_force(std::int64_t step, double time_ps, const Vec3* f);
  /// A scalar observable (energies in eV, max_force in eV/A, max_displacement in A). MDAnalysis
  /// reads observables at the position frame index: append each exactly once per position frame.
  void append_observable(std::string_view name, std::int64_t step, double time_ps, double value,
                         std::string_view unit = {});
  /// Per-particle stress (LAMMPS stress/atom, bar*A^3, order xx yy zz xy xz yz); one or more
  /// frames.
  void write_stress(std::int64_t step, double time_ps, const std::array<double, 6>* s);
  /// Flush, close and rename into place. Throws delam::Error on failure.
  void close();

  std::size_t particles() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_header(const H5mdHeader& header);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_, temp_;
};

struct H5mdFrame {
  std::string file;
  std::int64_t frame = 0, frames = 0;  ///< index read, number of position frames
  std::int64_t step = 0;
  double time_ps = 0;
  std::vector<std::int64_t> ids;
  std::vector<Vec3> x;                        ///< A
  H5mdBox box;                                ///< periodic_xy from delam_boundary
  std::vector<std::array<double, 6>> stress;  ///< bar*A^3 at this step, empty if not stored
  std::int64_t stress_step = -1;              ///< step of the stress frame used
  std::string scenario_toml, model, creator_version;
};

/// Read one position frame (0 = first, -1 = last) with ids, box, stress at the same step (or
/// the only stress frame when it is the last step read), and the stored scenario/model.
/// Throws delam::InputError for files that are not delam H5MD of a known version.
H5mdFrame read_h5md_frame(const std::filesystem::path& path, std::int64_t frame = -1);

}  // namespace delam::io
