#pragma once
// The force field a run uses, chosen once (make_force_field): the SIMD lattice kernel for sheets
// on their own lattice, the reference driver for anything else. Dynamics, FIRE and the energy
// reports all go through this interface.
#include <memory>
#include <span>
#include <vector>

#include "delam/coarse/model.hpp"

namespace delam::coarse {

/// Positions or forces as three arrays of N doubles (x, y, z), A or eV/A.
struct SoA {
  std::vector<double> x, y, z;
  void resize(std::size_t n) {
    x.resize(n);
    y.resize(n);
    z.resize(n);
  }
  std::size_t size() const { return x.size(); }
  void fill(double v);
};

SoA to_soa(std::span<const Vec3> v);
void from_soa(const SoA& s, std::span<Vec3> v);

class ForceField {
 public:
  virtual ~ForceField() = default;
  /// F(x) of every potential term (no damping) into f (overwritten, size N, eV/A) at positions
  /// x (A, unwrapped); returns each term's energy (eV). Throws delam::Error naming the first
  /// particle at or below the substrate.
  virtual Energies compute(const SoA& x, SoA& f) = 0;
  /// Threads the caller may use for its own per-particle loops (1 for the reference driver).
  virtual int threads() const = 0;
};

/// The lattice kernel when sys.lattice is set (topology implicit; `threads` threads, capped so
/// that each has at least 10 000 particles; results do not depend on it), else the reference
/// driver. The lattice kernel keeps a copy of the model; the reference driver reads sys.model
/// and sys.topology, so `sys` must outlive it.
std::unique_ptr<ForceField> make_force_field(const System& sys, int threads);

}  // namespace delam::coarse
