#pragma once
// The paper's damped protocol: run until no particle moves more than a tolerance between two
// snapshots a fixed number of steps apart (Appendix A).
#include <cstdint>
#include <filesystem>
#include <string>

#include "delam/coarse/model.hpp"

namespace delam::coarse {

struct ProtocolOptions {
  std::int64_t snapshot_interval = 10000;  ///< steps between snapshots
  double tolerance = 0.01;                  ///< A
  std::int64_t max_steps = 2000000;
  bool quiet = false;                       ///< no progress lines
  int threads = 1;                          ///< threads of the lattice kernel
};

struct ProtocolResult {
  std::int64_t steps = 0;
  bool criterion_met = false;
  double last_max_displacement = 0;  ///< A, between the last two snapshots
  double max_force = 0;              ///< max |F| of the potential terms at the end, eV/A
  double wall_seconds = 0;
  Energies energy;
};

/// Run chunks of snapshot_interval steps (each a LAMMPS `run`, as the exported deck does) until
/// a full chunk moved no particle more than `tolerance`, or max_steps is reached.
ProtocolResult run_damped_protocol(System& sys, const ProtocolOptions& options);

/// The per-particle outputs of a state: potential forces (with damping at the current velocity,
/// as LAMMPS' `run 0` reports them), per-atom energy and stress/atom.
struct StateReport {
  Evaluation eval;
  std::vector<Vec3> force;
  std::vector<Virial> stress;  ///< bar*A^3
  double kinetic = 0;
};
StateReport report_state(const System& sys);

/// A LAMMPS text dump of the state, sorted by id: id type x y z fx fy fz pe sxx syy szz sxy sxz syz
/// (type 1 for every particle, so that ase can read it; stress/atom in bar*A^3).
std::string format_state_dump(const System& sys, const StateReport& report);

}  // namespace delam::coarse
