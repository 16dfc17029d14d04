#pragma once
// The virtual experiments of `delam properties` on each model: the native CG (through
// coarse::build_model / evaluate_reference), the exported CG deck run by LAMMPS, and AIREBO
// graphene (models A and B) in LAMMPS. Lengths A, energies eV, energy per area eV/A^2.
#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "delam/properties/analysis.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::properties {

/// 2D elastic constants from the nine-state stencil on one periodic cell (internal relaxation at
/// fixed box in every state).
struct ElasticExperiment {
  std::string cell;  ///< "12 x 12 CG particles", "5 x 9 rectangular cells"
  int atoms = 0;
  double area = 0;    ///< unstrained cell area, A^2
  double strain = 0;  ///< stencil step d
  std::vector<StrainPoint> points;
  ElasticConstants constants;
  double residual_stress_N_per_m[2] = {0, 0};  ///< LAMMPS virial of the reference (AIREBO)
};

/// Rolled sheets (CG cylinders, AIREBO nanotubes), relaxed at fixed axial period.
struct BendingExperiment {
  std::vector<BendingPoint> points;
  BendingFit fit;
  std::string geometry;  ///< what was rolled and how
};

struct AdhesionExperiment {
  std::vector<AdhesionPoint> curve;
  AdhesionAnalysis analysis;
  std::string method;  ///< how the curve was computed
  /// Model A only: the closed form rho E_lj(h) at the same heights, and the total +z force on
  /// the sheet atoms in LAMMPS per area (eV/A^3; the wall's force) for the -dE/dh check.
  std::vector<double> closed_form, fix_force_per_area;
  /// Model B only: other in-plane registries of the rigid sheet (shift A, Gamma eV/A^2, h0 A).
  struct Registry {
    double shift_x = 0, shift_y = 0, work = 0, equilibrium_height = 0;
  };
  std::vector<Registry> registries;
};

/// Options shared by every experiment.
struct ExperimentOptions {
  std::string lmp = "lmp";           ///< LAMMPS executable
  std::filesystem::path potentials;  ///< CH.airebo, SiC.tersoff (empty: as atomistic generate)
  double strain = 1e-3;              ///< stencil step (engineering strain)
  // CG
  int coarse_cell = 12;                                ///< nx = ny of the CG elastic cell
  std::vector<int> coarse_tubes{32, 48, 64, 96, 128};  ///< particles around each CG cylinder
  int coarse_tube_rows = 4;                            ///< rows along the cylinder axis
  double fire_tolerance = 1e-9;                        ///< eV/A
  // AIREBO
  std::vector<std::array<int, 2>> airebo_cells{{{5, 9}}, {{10, 16}}};  ///< nx x ny cells
  std::vector<int> airebo_tubes{6, 8, 10, 12, 15, 20, 25, 30};         ///< (n,n) armchair tubes
  int airebo_tube_cells = 5;                         ///< cells along the tube axis
  std::function<void(const std::string&)> progress;  ///< one line per finished step
};

// ---- native CG ----------------------------------------------------------------------------
ElasticExperiment coarse_elastic(const scenario::Scenario& s, const ExperimentOptions& o);
BendingExperiment coarse_bending(const scenario::Scenario& s, const ExperimentOptions& o);
/// The flat CG sheet's external energy per area at heights h, through evaluate_reference: every
/// adhesion and substrate term of the scenario's [coarse] model, whatever it is.
AdhesionExperiment coarse_adhesion(const scenario::Scenario& s, const std::vector<double>& heights);
/// Area per CG particle, sqrt(3)/2 a^2 (A^2).
double coarse_particle_area(const scenario::Scenario& s);

// ---- the exported CG deck in LAMMPS (same cells, same states), files under dir --------------
ElasticExperiment coarse_lammps_elastic(const scenario::Scenario& s, const ExperimentOptions& o,
                                        const std::filesystem::path& dir);
BendingExperiment coarse_lammps_bending(const scenario::Scenario& s, const ExperimentOptions& o,
                                        const std::filesystem::path& dir);

// ---- AIREBO graphene (the sheet of models A and B) ------------------------------------------
/// The relaxed flat reference of a cell: box relaxed to zero in-plane stress, then fixed.
struct AireboReference {
  double lx = 0, ly = 0;       ///< relaxed box, A
  double energy_per_atom = 0;  ///< eV
  int atoms = 0;
};
ElasticExperiment airebo_elastic(const scenario::Scenario& s, const ExperimentOptions& o,
                                 std::array<int, 2> cells, const std::filesystem::path& dir,
                                 AireboReference* reference);
BendingExperiment airebo_bending(const scenario::Scenario& s, const ExperimentOptions& o,
                                 const AireboReference& flat, const std::filesystem::path& dir);
/// Model A: the flat sheet (cell `cells`) at each height, the deck's own substrate.lmp (fix
/// wall/region lj126), run 0 per height; closed form alongside.
AdhesionExperiment model_a_adhesion(const scenario::Scenario& s, const ExperimentOptions& o,
                                    const std::vector<double>& heights,
                                    const std::filesystem::path& dir);
/// Model B: the flat sheet over the frozen Si(001) slab of the deck (commensurate periodic cell),
/// C-Si Tersoff energy per area at each height of the sheet above the top Si layer, run 0 each.
AdhesionExperiment model_b_adhesion(const scenario::Scenario& s, const ExperimentOptions& o,
                                    const std::vector<double>& heights,
                                    const std::filesystem::path& dir);

/// Graphene areal density of the atomistic lattice, 4 / (3 sqrt(3) d^2), atoms/A^2.
double graphene_density(const scenario::Scenario& s);

}  // namespace delam::properties
