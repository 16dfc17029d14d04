#pragma once
// The coarse-grained model of Appendix A as typed parameters, a system (topology + state), and
// the force evaluation. Strings never get here: scenarios are turned into these structs first.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "delam/coarse/box.hpp"
#include "delam/coarse/reference_driver.hpp"
#include "delam/coarse/terms.hpp"
#include "delam/coarse/topology.hpp"
#include "delam/scenario/lattice.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

struct Model {
  BondHarmonic bond;
  ImproperHarmonic improper;
  SubstrateWall wall;
  std::vector<SphereIndenter> indenters;  ///< scenario particle order
  Adhesion adhesion;                      ///< all particles (constant force or lj wall)
  EdgeSprings edge;                       ///< open sheets only
  std::vector<ConstantForce> nuclei;      ///< scenario nucleus order
  double damping = 0;                     ///< gamma, eV ps/A^2
  double mass = 1;                        ///< g/mol
  double timestep = 0;                    ///< ps
  SimBox box;
  double stress_volume = 0;  ///< per-particle volume for the GPa conversion, A^3 (area x 3n)
  /// Interior rectangle (A) whose outside is the edge band; meaningless for periodic sheets.
  double inner_xlo = 0, inner_xhi = 0, inner_ylo = 0, inner_yhi = 0;
};

/// State arrays of N particles: positions (A, unwrapped), velocities (A/ps), forces (eV/A).
struct State {
  std::vector<Vec3> x, v, f;
  void resize(std::size_t n) {
    x.resize(n);
    v.resize(n);
    f.resize(n);
  }
};

struct System {
  /// Set when the particles are a sheet lattice in index order and topology is
  /// build_sheet_topology(*lattice): the fast lattice kernel applies.
  std::optional<scenario::SheetLattice> lattice;
  Topology topology;
  Model model;
  State state;
  std::vector<std::int64_t> ids;  ///< LAMMPS atom id of each particle (index + 1 for sheets)
  std::int64_t step = 0;          ///< timestep counter, as LAMMPS' ntimestep
};

/// Build the model of a scenario. Group membership (edge band, nuclei) and spring anchors come
/// from `x` as given, the way LAMMPS defines groups and fix spring/self when the deck runs.
Model build_model(const scenario::Scenario& s, const scenario::SheetLattice& lattice,
                  std::span<const Vec3> x);

/// A flat sheet at height z0 above the tallest particle (scenario start), zero velocities.
System build_flat_sheet(const scenario::Scenario& s);

/// Height of the flat start, A: tallest particle (diameter) + coarse.start_gap.
double start_height(const scenario::Scenario& s);

struct EvalOptions {
  bool virial = false;  ///< accumulate the per-particle virial of bonds and impropers
  bool per_atom_energy = false;
  bool damping = true;  ///< include -gamma v (as LAMMPS' fix viscous does in setup)
};

struct Evaluation {
  Energies energy;
  std::vector<Virial> virial;  ///< empty unless requested, eV
  std::vector<double> pe;      ///< bond/2 + improper/4 shares, eV; empty unless requested
};

/// Reference evaluation (the oracle for any faster path) at positions x (size N, A): clears and
/// fills `force` (eV/A) with every term in the order of the exported deck (bonds, impropers,
/// adhesion, wall, indenters, edge springs, nuclei, viscous with sys.state.v). Throws
/// delam::Error if a particle is at or below the substrate.
Evaluation evaluate_reference(const System& sys, std::span<const Vec3> x, std::span<Vec3> force,
                              const EvalOptions& options);
/// The same at the system's positions sys.state.x.
Evaluation evaluate_reference(const System& sys, std::span<Vec3> force, const EvalOptions& options);

/// Kinetic energy sum m v^2 / 2 (eV).
double kinetic_energy(const System& sys);

/// LAMMPS compute stress/atom (keywords ke bond improper), bar*A^3, LAMMPS order
/// xx yy zz xy xz yz: S_ab = -(mvv2e m v_a v_b + W_ab) nktv2p.
std::vector<Virial> stress_per_atom(const System& sys, std::span<const Virial> virial);

/// The paper's conversion: sigma (GPa) = S * 1e-4 / V with V = stress_area * 3n A^3.
double stress_to_GPa(const Model& model, double s_bar_A3);

}  // namespace delam::coarse
