#pragma once
// Damped molecular dynamics exactly as LAMMPS runs the paper's deck.
#include <cstdint>
#include <functional>
#include <memory>

#include "delam/coarse/force_field.hpp"
#include "delam/coarse/model.hpp"

namespace delam::coarse {

/// Velocity Verlet with viscous damping: LAMMPS fix nve + fix viscous + the model's fixes.
/// Per step (dt in ps, dtf = dt/2 * ftm2v):
///   v += dtf/m f;  x += dt v;  f = F(x) - gamma v;  v += dtf/m f
/// where the damping uses the half-step velocity, as LAMMPS' post_force does. Every `run` starts
/// with LAMMPS' setup: f = F(x) - gamma v at the current (full-step) velocity.
///
/// One loop for every system, on structure-of-arrays copies of the state; the forces come from
/// make_force_field(sys, threads): the lattice kernel for sheets on their lattice (the trajectory
/// is bitwise independent of the thread count), the reference driver otherwise.
class DampedDynamics {
 public:
  explicit DampedDynamics(System& sys, int threads = 1);
  ~DampedDynamics();
  DampedDynamics(const DampedDynamics&) = delete;
  DampedDynamics& operator=(const DampedDynamics&) = delete;

  /// LAMMPS `run n`: setup, then n steps. Throws delam::Error naming the step and particle if a
  /// particle reaches the substrate plane or a coordinate becomes non-finite.
  void run(std::int64_t n);

  /// Potential-energy terms and the largest potential force |F| (no damping) at the current x.
  Energies energies(double* max_force = nullptr) const;

  /// The force field of this run (chosen once, in the constructor).
  ForceField& force_field() const { return *forces_; }

  /// Called with the step counter every 1024 steps inside run() (progress lines during long
  /// chunks); it must not touch the system.
  std::function<void(std::int64_t step)> on_block;

 private:
  System& sys_;
  std::unique_ptr<ForceField> forces_;
};

/// Largest |x_i - y_i| over particles, A.
double max_displacement(std::span<const Vec3> x, std::span<const Vec3> y);

/// Index of the first particle with a non-finite coordinate, or -1.
std::int64_t first_non_finite(std::span<const Vec3> x);

}  // namespace delam::coarse
