#pragma once
// The reference driver: loops over a term's interactions, calls the term's evaluator
// (terms/*.hpp) and owns every tally: forces, the virial split of bonded terms into per-particle
// shares, and the per-particle energy. evaluate_reference() (model.hpp) runs it for every term.
#include <span>

#include "delam/coarse/box.hpp"
#include "delam/coarse/terms/adhesion_constant.hpp"
#include "delam/coarse/terms/adhesion_lj.hpp"
#include "delam/coarse/terms/bond_harmonic.hpp"
#include "delam/coarse/terms/common.hpp"
#include "delam/coarse/terms/external.hpp"
#include "delam/coarse/terms/improper_harmonic.hpp"
#include "delam/coarse/topology.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// The model's adhesion to the substrate plane: one of two evaluators.
struct Adhesion {
  scenario::AdhesionKind kind = scenario::AdhesionKind::constant;
  ConstantAdhesion constant;  ///< kind constant: F_z = -adhesion_force
  LjWall126 lj;               ///< kind lj
};

/// Adds the force of every bond to acc.force (size N) and returns the total energy (eV).
/// Virial per bond: del_a del_b fscale (del = x_i - x_j), half to each end; energy: half to each
/// end (LAMMPS ev_tally with newton_bond on).
double compute_bonds(const BondHarmonic& p, std::span<const Bond> bonds, const SimBox& box,
                     std::span<const Vec3> x, const Accumulators& acc);

/// Adds forces to acc.force and returns the total energy (eV). Virial per quadruplet:
/// u f_I + w f_K + (t + w) f_L (= sum_k x_k f_k), a quarter to each of the four; energy likewise.
double compute_impropers(const ImproperHarmonic& p, std::span<const Quad> quads, const SimBox& box,
                         std::span<const Vec3> x, const Accumulators& acc);

/// Substrate wall on every particle: adds F_z to f (size N), returns the energy (eV); throws
/// delam::Error naming the first particle at or below the plane.
double compute_wall(const SubstrateWall& p, std::span<const Vec3> x, std::span<Vec3> f);

/// Adhesion on every particle (either kind): adds F_z to f, returns the energy (eV).
double compute_adhesion(const Adhesion& p, std::span<const Vec3> x, std::span<Vec3> f);

/// Every indenter on every particle (in-plane minimum image): adds forces, returns the energy.
double compute_indenters(std::span<const SphereIndenter> spheres, const SimBox& box,
                         std::span<const Vec3> x, std::span<Vec3> f);

/// The constant force on its members: adds forces, returns the energy (eV).
double compute_constant_force(const ConstantForce& p, std::span<const Vec3> x, std::span<Vec3> f);

/// The edge springs on their members: adds forces, returns the energy (eV).
double compute_edge_springs(const EdgeSprings& p, std::span<const Vec3> x, std::span<Vec3> f);

}  // namespace delam::coarse
