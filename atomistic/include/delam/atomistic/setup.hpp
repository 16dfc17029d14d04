#pragma once
// The atomistic system of a scenario (paper, Appendix C): a graphene sheet above the substrate
// of model A (LJ wall: plane + spheres, no atoms) or model B (frozen Si crystal + carved spheres).
//
// Frame (every coordinate delam and the decks write): A, origin at the sheet centre, x along the
// armchair direction of the graphene, y along zigzag, substrate plane z = 0 (model A: the LJ
// wall plane; model B: the top (001) atomic layer of the Si slab). Particles rest on that plane
// (centre at z = R) where the scenario puts them (its layout, rotated by
// atomistic.particle_rotation_deg about the origin for every model).
#include <cstdint>
#include <string>
#include <vector>

#include "delam/common/vec3.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::atomistic {

inline constexpr int kCarbonType = 1;            ///< LAMMPS atom type of the sheet
inline constexpr int kSiliconType = 2;           ///< LAMMPS atom type of the substrate (model B)
inline constexpr double kCarbonMass = 12.011;    ///< g/mol
inline constexpr double kSiliconMass = 28.0855;  ///< g/mol
/// Most atoms an atomistic setup may have (sheet + slab + particles; 25 x the paper's ~4 M-atom
/// model B), checked on the scenario before anything is allocated (README "Input limits").
inline constexpr std::int64_t kMaxAtomisticAtoms = 100'000'000;
/// Memory of `atomistic generate` per atom, bytes (positions, types, the data-file text buffer),
/// for the estimate in the refusal message.
inline constexpr double kAtomisticBytesPerAtom = 100;
/// Range of the C-Si Tersoff interaction of the derived SiC file (R + D of the C-Si entries), A.
inline constexpr double kCSiTersoffRange = 2.36 + 0.15;

/// Rectangular 4-atom graphene cell: a_x = 3 d along x (armchair), a_y = sqrt(3) d along y
/// (zigzag); basis (0, 0), (d, 0), (3d/2, a_y/2), (5d/2, a_y/2). nx x ny cells. Open sheets drop
/// the one-bond atoms the tiling leaves on the two edges parallel to y (basis 0 of the first
/// column, basis 3 of the last) and at two corners (basis 1 of cell (0, 0), basis 2 of cell
/// (nx-1, ny-1)), so that those edges are plain zigzag edges: such "whiskers" flip back and forth
/// for thousands of steps and hold up the relaxation (measured).
struct GrapheneLattice {
  double d = 1.39675;  ///< C-C distance, A
  int nx = 0, ny = 0;  ///< cells along x, y
  bool periodic = false;

  double cell_x() const { return 3.0 * d; }
  double cell_y() const;
  /// Periodic box (= nx a_x by ny a_y), A.
  double size_x() const { return nx * cell_x(); }
  double size_y() const { return ny * cell_y(); }
  std::int64_t atoms() const { return 4LL * nx * ny - (periodic ? 0 : 2LL * ny + 2); }
};

/// A substrate sphere of the frame (A). `particle` indexes Scenario::particles; images are the
/// periodic copies that reach into the box.
struct Sphere {
  Vec3 center;
  double radius = 0;
  int particle = 0;
  bool image = false;
  int shift_x = 0, shift_y = 0;  ///< image: centre = primary + (shift_x Lx, shift_y Ly)
};

/// Model B crystal: diamond cubic, conventional cell a (periodic: strained to fit the box).
struct SiliconSlab {
  double a = 5.431;                           ///< unstrained lattice constant, A
  double ax = 0, ay = 0;                      ///< in-plane cell lengths used, A
  int cells_x = 0, cells_y = 0;               ///< periodic: cells across the box
  double strain_x = 0, strain_y = 0;          ///< ax / a - 1, ay / a - 1
  double bottom = 0;                          ///< lowest atom, A (top layer at z = 0)
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;  ///< in-plane extent of the slab atoms, A
};

struct AtomisticSetup {
  scenario::AtomisticModel model = scenario::AtomisticModel::lj_wall;
  GrapheneLattice lattice;
  bool periodic = false;
  Vec3 box_lo, box_hi;  ///< data-file box, A (open: the minimum of the shrink-wrapped box)
  std::vector<Vec3> x;  ///< sheet atoms first (ids 1..sheet_atoms), then the Si
  std::vector<int> type;
  std::int64_t sheet_atoms = 0, slab_atoms = 0, particle_atoms = 0;
  std::vector<Sphere> spheres;   ///< primary spheres, then (periodic) images
  double substrate_top = 0;      ///< highest substrate point, A
  double interaction_range = 0;  ///< model A: LJ cutoff; model B: C-Si Tersoff range, A
  double start_height = 0;       ///< stage (ii): lowest sheet atom at this z, A
  std::int64_t away_atoms = 0;  ///< sheet atoms the contact criterion measures (in-plane, at start)
  SiliconSlab silicon;

  std::int64_t atom_count() const { return static_cast<std::int64_t>(x.size()); }
  std::size_t primary_spheres() const;
};

/// Graphene cell counts for the scenario's [sheet]: nx = round(Lx / 3d), ny = round(Ly / sqrt(3) d)
/// (at least 1). Periodic model B picks, within 5 % of the request, the counts whose box the Si
/// lattice fits with the least strain. Throws delam::InputError when no count fits max_strain.
GrapheneLattice graphene_lattice(const scenario::Scenario& s);

/// "100.57 x 99.19 nm (24 x 41 cells = 3936 C, open)", noting a difference from the request.
std::string describe_lattice(const scenario::Scenario& s, const GrapheneLattice& lattice);

/// Build every atom and the substrate geometry in the frame above. Throws delam::InputError
/// (scenario file, key, value) for geometry the atomistic models cannot represent: several
/// layers, a rotated particle off an open sheet, no sheet atom left for the contact criterion.
AtomisticSetup build_setup(const scenario::Scenario& s);

}  // namespace delam::atomistic
