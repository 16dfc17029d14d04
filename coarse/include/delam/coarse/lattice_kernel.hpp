#pragma once
// The fast force path for sheets on their own lattice: topology implicit in the lattice (no index
// lists), structure-of-arrays state, SIMD loops over rows, threads over fixed row blocks.
// It calls the same evaluators (terms/*.hpp) as the reference driver, whose evaluate_reference()
// is its oracle (tests/coarse/unit/{lattice_kernel,force_field,terms}_test.cpp).
#include <cstdint>
#include <span>
#include <vector>

#include "delam/coarse/force_field.hpp"
#include "delam/coarse/model.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::coarse {

/// Forces and energies of the full model (bonds, impropers, adhesion, wall, indenters, edge
/// springs, nuclei; no damping) for a sheet whose particle (i, j) is index j nx + i and whose
/// topology is build_sheet_topology(lattice). Results are bitwise independent of the thread
/// count: rows are processed in fixed blocks of 8, blocks of one colour in parallel, colours in
/// order, and energies are summed per block in block order.
class LatticeForces final : public ForceField {
 public:
  LatticeForces(const scenario::SheetLattice& lattice, const Model& model, int threads = 1);

  /// F(x) into f (overwritten). Returns the energy of every term (eV). Throws delam::Error naming
  /// the first particle at or below the substrate.
  Energies compute(const SoA& x, SoA& f) override;

  int threads() const override { return threads_; }

 private:
  template <class AdhesionTerm>
  Energies compute_with(const AdhesionTerm& adhesion, const SoA& x, SoA& f);
  struct Block {
    int row_begin, row_end;
  };
  void rows_internal(const SoA& x, SoA& f, int row_begin, int row_end, double& e_bond,
                     double& e_quad, std::vector<double>& scratch) const;
  void update_indenter_candidates(const SoA& x);

  scenario::SheetLattice lat_;
  Model model_;
  int threads_;
  std::vector<std::vector<Block>> colours_;   // blocks grouped by colour
  std::vector<std::vector<int>> candidates_;  // per indenter: particles within reach
  std::vector<double> cand_x_, cand_y_;       // in-plane positions when candidates were built
  double skin_ = 10.0;                        // A
  std::vector<std::vector<double>> scratch_;  // per thread: 15 x nx row buffers
  std::vector<double> block_bond_, block_quad_;
};

}  // namespace delam::coarse
