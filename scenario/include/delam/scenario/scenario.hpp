#pragma once
// A scenario: one physical situation (sheet, substrate particles, nuclei) and the parameters of
// every model run on it. Read from a versioned TOML file (schema 1); see README "Scenario format".
// Geometry is in nm with x, y measured from the sheet centre; model parameters are in LAMMPS
// metal units (A, eV, ps, g/mol) as the paper (Appendix A) gives them.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace delam::scenario {

inline constexpr int kSchemaVersion = 1;

/// Size limits of a scenario (README "Input limits"); a scenario beyond them is refused by the
/// reader, naming the key, the count and the memory it would take, before any model allocates.
/// The coarse lattice: at most 50 million particles (30 x the 1.66 M-particle paper sheet; the
/// lattice indexes particles with int).
inline constexpr std::int64_t kMaxCoarseParticles = 50'000'000;
/// Memory of a coarse run per lattice particle, bytes (measured peak RSS slope of `delam coarse
/// run`, README "Input limits"); used for the estimate in the refusal message.
inline constexpr double kCoarseBytesPerParticle = 1500;
/// [[particles]] tables a scenario may list (their overlap check is pairwise).
inline constexpr std::int64_t kMaxListedParticles = 20'000;
/// Listed plus generated substrate particles.
inline constexpr std::int64_t kMaxSubstrateParticles = 1'000'000;

struct Vec2 {
  double x = 0, y = 0;
};

/// Angstrom per nanometre: scenario files give lengths in nm, every model works in A.
inline constexpr double kAngstromPerNm = 10.0;

enum class Boundary { open, periodic };
enum class BendingKernel {
  lammps,  ///< improper_style harmonic exactly, including its sin clamp at 0.001
  exact,   ///< E = k_b (chi - chi0)^2 with its true gradient
};
/// Adhesion of the CG sheet to the substrate plane.
enum class AdhesionKind {
  constant,  ///< the paper's: a constant downward force on every particle (fix addforce)
  lj,        ///< a 12-6 wall per particle, model A's wall summed over the atoms it stands for
};

struct Sheet {
  Vec2 size_nm;    ///< requested in-plane size [Lx, Ly], nm
  int layers = 1;  ///< n: number of graphene layers
  Boundary boundary = Boundary::open;

  /// Requested in-plane size [Lx, Ly], A.
  Vec2 size_A() const { return {size_nm.x * kAngstromPerNm, size_nm.y * kAngstromPerNm}; }
  /// Half the requested size [Lx/2, Ly/2], A: the sheet spans [-Lx/2, Lx/2] x [-Ly/2, Ly/2].
  Vec2 half_size_A() const { return {size_nm.x * 5.0, size_nm.y * 5.0}; }
};

/// A sphere resting on the substrate plane z = 0 (centre at z = R).
struct Particle {
  /// Where the particle is, in every model (coarse, atomistic, scalar, FvK, compare): the listed
  /// centre rotated by atomistic.particle_rotation_deg about the sheet centre (wrapped into the
  /// cell on periodic sheets); generated (particle_field) particles are placed, not rotated.
  Vec2 center_nm;
  double diameter_nm = 0;
  Vec2 listed_center_nm;  ///< the centre as the scenario file lists it (messages only)

  /// center_nm in A.
  Vec2 center_A() const { return {center_nm.x * kAngstromPerNm, center_nm.y * kAngstromPerNm}; }
  /// Sphere radius R = diameter / 2, A.
  double radius_A() const { return diameter_nm * 5.0; }
};

/// Random particle field: Poisson-disc-like random sequential placement.
struct ParticleField {
  double density_per_um2 = 0;  ///< number density, particles per um^2 of sheet
  double diameter_nm = 0;
  std::uint64_t seed = 1;
  double min_separation_nm = 0;  ///< minimum centre-to-centre distance (>= diameter)
  double margin_nm = 0;          ///< extra distance of every footprint from the sheet edge

  /// Sphere radius R = diameter / 2, A.
  double radius_A() const { return diameter_nm * 5.0; }
};

/// A nucleus rectangle in A, in the one arithmetic every model uses to test membership (so the
/// coarse model, its LAMMPS deck and compare agree bit for bit): a point (x, y) is inside when
/// 0 <= along <= length and |across| <= half_width, with along = (x - x0) ux + (y - y0) uy and
/// across = -(x - x0) uy + (y - y0) ux.
struct NucleusFrame {
  double x0 = 0, y0 = 0;  ///< start of the centre line (from), A
  double ux = 0, uy = 0;  ///< unit vector from -> to
  double length = 0;      ///< |to - from|, A
  double half_width = 0;  ///< A
};

/// Rectangle around the centre line from_nm -> to_nm, width_nm wide; the sheet particles
/// inside it (at the start) are pulled up with a constant force.
struct Nucleus {
  Vec2 from_nm, to_nm;
  double width_nm = 0;
  double force = 0.01;  ///< eV/A, upward (+z)

  /// Start of the centre line, A.
  Vec2 from_A() const { return {from_nm.x * kAngstromPerNm, from_nm.y * kAngstromPerNm}; }
  /// End of the centre line, A.
  Vec2 to_A() const { return {to_nm.x * kAngstromPerNm, to_nm.y * kAngstromPerNm}; }
  /// Half the rectangle's width (distance from the centre line to its long sides), A.
  double half_width_A() const { return width_nm * 5.0; }
  /// The rectangle's frame in A (see NucleusFrame).
  NucleusFrame frame_A() const {
    NucleusFrame f;
    f.x0 = from_nm.x * kAngstromPerNm;
    f.y0 = from_nm.y * kAngstromPerNm;
    const double dx = to_nm.x * kAngstromPerNm - f.x0, dy = to_nm.y * kAngstromPerNm - f.y0;
    f.length = std::hypot(dx, dy);
    f.ux = dx / f.length;
    f.uy = dy / f.length;
    f.half_width = half_width_A();
    return f;
  }
};

/// Every Appendix A parameter of the coarse-grained model. Defaults are the paper's values.
/// Every key of [coarse] is the value at coarsening = 1 (docs/coarsening.md): the model's one
/// derivation (delam::coarse::derive_constants) scales the per-particle ones by the coarsening.
struct CoarseParams {
  /// c: the lattice spacing is c * lattice and every per-particle constant is scaled from the
  /// values below (coarse::derive_constants); 1 is the paper's model bit for bit, < 1 is finer.
  double coarsening = 1.0;
  double lattice = 5.0;     ///< a: lattice spacing = bond rest length at c = 1, A
  double mass = 1.0;        ///< particle mass, g/mol (not given by the paper; README)
  double k_stretch = 20.0;  ///< k_s* per layer, eV/A^2: k_s = n k_stretch
  double k_bend = 1.0;      ///< k_b* per layer^3, eV/rad^2: k_b = n^3 k_bend
  BendingKernel bending_kernel = BendingKernel::lammps;
  AdhesionKind adhesion = AdhesionKind::constant;
  double adhesion_force = 0.001;  ///< constant: downward force on every particle, eV/A
  /// lj: E(z) = 4 eps [(sigma/z)^12 - (sigma/z)^6] - E(cutoff) for z < cutoff, per particle.
  /// Resolved when read: omitted keys take model A's wall ([atomistic.lj]) with eps multiplied
  /// by lj_carbons_per_particle() (see lj_adhesion_defaults). 0 when adhesion = "constant".
  double adhesion_lj_epsilon = 0;  ///< eV per CG particle
  double adhesion_lj_sigma = 0;    ///< A
  double adhesion_lj_cutoff = 0;   ///< A
  /// lj only: the run's approach stage (docs/model.md "approach stage"): a downward force on
  /// every particle, eV/A, added to the lj wall until the criterion is met, then removed and the
  /// pure lj model run to the criterion. 0: no approach stage (a sheet that starts beyond the lj
  /// cutoff then never feels the wall). A per-particle force: x c^2 like adhesion_force.
  double approach_force = 0;
  double wall_epsilon = 1.0;     ///< substrate wall stiffness eps, eV/A^2
  double wall_cutoff = 1.0;      ///< substrate wall range r_c, A
  double indent_k = 1.0;         ///< nanoparticle indenter K, eV/A^3
  double edge_spring_k = 0.001;  ///< in-plane edge friction springs, eV/A^2 (open sheets)
  double edge_band_nm = 5.0;     ///< particles outside a rectangle this far in from every edge
  double damping = 5e-4;         ///< viscous gamma, eV ps/A^2
  double timestep = 0.0005;      ///< ps
  double start_gap = 2.0;        ///< flat start this far above the tallest particle, A
  std::int64_t snapshot_interval = 10000;  ///< steps between the criterion's snapshots
  double displacement_tolerance = 0.01;    ///< criterion: max displacement per snapshot, A
  std::int64_t max_steps = 2000000;        ///< damped runs stop here at the latest
  double stress_area = 12.5;               ///< per-particle area for the stress conversion, A^2
  double layer_thickness = 3.0;            ///< per-layer thickness for the stress conversion, A
};

/// Atomistic models of the substrate (paper, Appendix C).
enum class AtomisticModel {
  lj_wall,  ///< "A": LJ 12-6 between each C atom and the substrate surfaces (plane + spheres)
  silicon,  ///< "B": frozen diamond Si crystal, (001) surface, C-Si Tersoff
};

/// Model A: E(r) = 4 eps [(sigma/r)^12 - (sigma/r)^6] - E(cutoff) for r < cutoff, r = distance of
/// a C atom from the substrate plane z = 0 or from a particle's spherical surface (paper: C-SiO2).
struct LjWallParams {
  double epsilon = 0.04;  ///< eV
  double sigma = 1.0;     ///< A
  double cutoff = 25.0;   ///< A
};

/// Model B: diamond-cubic Si with its (001) top atomic layer at z = 0; the particles are the atoms
/// of the same crystal inside each sphere. Frozen (never integrated).
struct SiliconParams {
  double lattice = 5.431;     ///< cubic lattice constant, A
  double thickness_nm = 3.0;  ///< slab depth below z = 0 (paper: ~3 million Si atoms at 140 nm)
  double margin_nm = 2.0;     ///< open sheets: the slab extends this far beyond the sheet
  double max_strain = 0.01;   ///< periodic sheets: largest allowed strain of the Si to fit the box
};

/// The four-stage protocol of Appendix C, run entirely inside the generated deck.
struct AtomisticProtocol {
  // (i) CG minimisation of the sheet alone
  double minimize_energy_tolerance = 1e-10;  ///< minimize etol (relative energy change)
  double minimize_force_tolerance =
      1e-6;  ///< eV/A, minimize ftol (norm of the global force vector)
  std::int64_t minimize_max_iterations = 10000;
  // (ii) placement and approach
  double start_gap = 1.0;  ///< A beyond the interaction range above the highest substrate point
  double approach_velocity = 1.0;  ///< A/ps toward the substrate
  // (iii) NVE + Berendsen until in contact
  double temperature = 300.0;     ///< K
  double thermostat_tau = 0.1;    ///< ps
  double timestep = 0.001;        ///< ps
  std::int64_t seed = 4928459;    ///< velocity seed
  double press_force = 1e-3;      ///< eV/A on sheet atoms not in contact while the sheet approaches
                                  ///< slower than approach_velocity (0 = paper verbatim)
  double contact_distance = 2.0;  ///< A above the substrate plane; default A: 2 sigma, B: 3 A
  double contact_fraction = 0.9;  ///< of the sheet atoms away from the particles
  double particle_clearance = 5.0;    ///< "away from the particles": in-plane distance > this x R
                                      ///< from every particle centre (tents reach ~4 R)
  std::int64_t check_interval = 100;  ///< steps between contact / motion checks
  std::int64_t contact_max_steps = 200000;  ///< stage (iii) ends here at the latest
  // (iv) damped relaxation
  double damping = 0.01;                ///< fix viscous gamma, eV ps/A^2
  std::int64_t motion_interval = 1000;  ///< steps between the stop criterion's snapshots
  double motion_tolerance = 0.01;       ///< stop: largest atom displacement per motion_interval, A
  std::int64_t relax_max_steps = 500000;  ///< stage (iv) ends here at the latest
  // outputs
  std::int64_t dump_interval = 10000;  ///< steps between trajectory frames
};

/// Everything the atomistic setups read from [atomistic]. Defaults are the paper's values.
struct AtomisticParams {
  AtomisticModel model = AtomisticModel::lj_wall;
  double bond_length = 1.39675;  ///< initial C-C distance d, A (AIREBO minimum, this LAMMPS)
  /// The listed particle layout rotated about the sheet centre, degrees, for EVERY model (paper
  /// Fig. 7: "in both cases ... the centre-centre line at 10 degrees to the x axis", the armchair
  /// direction). Default 0: no hidden rotation; the paper's inputs set 10.
  double particle_rotation_deg = 0.0;
  LjWallParams lj;
  SiliconParams silicon;
  AtomisticProtocol protocol;
};

const char* to_string(AtomisticModel model);  ///< "A" / "B"

/// The scalar height-field ("fuse") model of Appendix B,
///   B grad^4 z - E grad^2 z + f(z - s) + p = 0,
/// for the sheet height z(x, y) over the substrate height s(x, y) (the plane z = 0 and the
/// upper surfaces of the particles), with the piecewise substrate force per area
///   f(d) = kappa d (d <= 0, contact), k d (0 < d <= z*, adhered), 0 (d > z*, delaminated).
/// Units are the paper's: nm and eV. Defaults are the paper's values (B, E, k, kappa, z*) with
/// the unit and sign choices README "Scalar height-field model" explains: f is restoring on both
/// branches (the paper prints -kappa z), k is read as a stiffness in eV/nm^4 (the paper prints
/// eV/nm^2, an adhesion-energy unit), and the downward load p (not in the paper) defaults to 0.
/// B and E are per layer and scale as the [coarse] constants do: n^3 B and n E.
struct ScalarParams {
  double lattice_nm = 0.5;            ///< square-lattice spacing, nm (paper: 5 A)
  double bending = 1.0;               ///< B per layer^3, eV
  double tension = 2.0e3;             ///< E per layer (the paper's "Young's modulus"), eV/nm^2
  double adhesion_k = 5.0;            ///< k: adhered-branch stiffness, eV/nm^4
  double contact_kappa = 1.0e4;       ///< kappa: contact-branch (hard repulsion) stiffness, eV/nm^4
  double z_star_nm = 0.0;             ///< z*: delamination threshold on d = z - s, nm
  double pressure = 0.0;              ///< p: uniform downward load, eV/nm^3 (not in the paper)
  std::int64_t max_iterations = 500;  ///< attachment updates before the solver gives up
};

struct Scenario {
  int schema = kSchemaVersion;
  std::string name;
  std::string description;
  Sheet sheet;
  std::vector<Particle> particles;  ///< listed plus generated (field), in that order
  std::optional<ParticleField> particle_field;
  std::vector<Nucleus> nuclei;
  CoarseParams coarse;
  AtomisticParams atomistic;
  ScalarParams scalar;

  std::filesystem::path source;   ///< the file it was read from ("<built-in>" for defaults)
  std::string text;               ///< the file's text (copied into run directories)
  std::uint64_t source_hash = 0;  ///< FNV-1a 64 of the file's bytes
};

/// Carbon atoms one CG particle stands for: N_C = n rho (sqrt(3)/2) a^2, with graphene's areal
/// density rho = 4 / (3 sqrt(3) d^2) (d = atomistic.bond_length, A; 0.3946 /A^2 at 1.39675 A),
/// a = coarse.lattice (A) and n = sheet.layers. Dimensionless (8.54 for the paper's monolayer).
double lj_carbons_per_particle(const Scenario& s);

/// The lj adhesion that omitted keys take: model A's wall (atomistic.lj epsilon, sigma, cutoff)
/// with epsilon x lj_carbons_per_particle(s). Returns {epsilon eV, sigma A, cutoff A}.
struct LjAdhesion {
  double epsilon = 0, sigma = 0, cutoff = 0;
};
LjAdhesion lj_adhesion_defaults(const Scenario& s);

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
