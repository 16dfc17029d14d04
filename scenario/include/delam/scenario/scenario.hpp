#pragma once
// A scenario: one physical situation (sheet, substrate particles, nuclei) and the parameters of
// every model run on it. Read from a versioned TOML file (schema 1); see README "Scenario format".
// Geometry is in nm with x, y measured from the sheet centre; model parameters are in LAMMPS
// metal units (A, eV, ps, g/mol) as the paper (Appendix A) gives them.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace delam::scenario {

inline constexpr int kSchemaVersion = 1;

struct Vec2 {
  double x = 0, y = 0;
};

enum class Boundary { open, periodic };
enum class BendingKernel {
  lammps,  ///< improper_style harmonic exactly, including its sin clamp at 0.001
  exact,   ///< E = k_b (chi - chi0)^2 with its true gradient
};

struct Sheet {
  Vec2 size_nm;           ///< requested in-plane size [Lx, Ly], nm
  int layers = 1;         ///< n: number of graphene layers
  Boundary boundary = Boundary::open;
};

/// A sphere resting on the substrate plane z = 0 (centre at z = R).
struct Particle {
  Vec2 center_nm;
  double diameter_nm = 0;
};

/// Random particle field: Poisson-disc-like random sequential placement.
struct ParticleField {
  double density_per_um2 = 0;   ///< number density, particles per um^2 of sheet
  double diameter_nm = 0;
  std::uint64_t seed = 1;
  double min_separation_nm = 0; ///< minimum centre-to-centre distance (>= diameter)
  double margin_nm = 0;         ///< extra distance of every footprint from the sheet edge
};

/// Rectangle around the centre line from_nm -> to_nm, width_nm wide; the sheet particles
/// inside it (at the start) are pulled up with a constant force.
struct Nucleus {
  Vec2 from_nm, to_nm;
  double width_nm = 0;
  double force = 0.01;  ///< eV/A, upward (+z)
};

/// Every Appendix A parameter of the coarse-grained model. Defaults are the paper's values.
struct CoarseParams {
  double lattice = 5.0;             ///< a: lattice spacing = bond rest length, A
  double mass = 1.0;                ///< particle mass, g/mol (not given by the paper; README)
  double k_stretch = 20.0;          ///< k_s* per layer, eV/A^2: k_s = n k_stretch
  double k_bend = 1.0;              ///< k_b* per layer^3, eV/rad^2: k_b = n^3 k_bend
  BendingKernel bending_kernel = BendingKernel::lammps;
  double adhesion_force = 0.001;    ///< downward force on every particle, eV/A
  double wall_epsilon = 1.0;        ///< substrate wall stiffness eps, eV/A^2
  double wall_cutoff = 1.0;         ///< substrate wall range r_c, A
  double indent_k = 1.0;            ///< nanoparticle indenter K, eV/A^3
  double edge_spring_k = 0.001;     ///< in-plane edge friction springs, eV/A^2 (open sheets)
  double edge_band_nm = 5.0;        ///< particles outside a rectangle this far in from every edge
  double damping = 5e-4;            ///< viscous gamma, eV ps/A^2
  double timestep = 0.0005;         ///< ps
  double start_gap = 2.0;           ///< flat start this far above the tallest particle, A
  std::int64_t snapshot_interval = 10000;  ///< steps between the criterion's snapshots
  double displacement_tolerance = 0.01;    ///< criterion: max displacement per snapshot, A
  std::int64_t max_steps = 2000000;        ///< damped runs stop here at the latest
  double stress_area = 12.5;        ///< per-particle area for the stress conversion, A^2
  double layer_thickness = 3.0;     ///< per-layer thickness for the stress conversion, A
};

struct Scenario {
  int schema = kSchemaVersion;
  std::string name;
  std::string description;
  Sheet sheet;
  std::vector<Particle> particles;           ///< listed plus generated (field), in that order
  std::optional<ParticleField> particle_field;
  std::vector<Nucleus> nuclei;
  CoarseParams coarse;

  std::filesystem::path source;  ///< the file it was read from ("<built-in>" for defaults)
  std::string text;              ///< the file's text (copied into run directories)
  std::uint64_t source_hash = 0; ///< FNV-1a 64 of the file's bytes
};

/// Read and validate a scenario file. Throws delam::InputError naming file, line, key and value
/// for syntax errors, unknown keys, wrong types, missing keys and impossible geometry.
Scenario read_scenario(const std::filesystem::path& file);

/// Parse scenario text (for built-ins and tests); `origin` names it in error messages.
Scenario parse_scenario(std::string_view text, const std::string& origin);

/// The built-in default: 40 x 40 nm monolayer, open, two 8 nm particles at (+-7.5, 0) nm.
std::string_view builtin_two_particles_toml();

/// FNV-1a 64-bit hash of a byte string (input hashes in run summaries).
std::uint64_t fnv1a64(std::string_view bytes);

}  // namespace delam::scenario
