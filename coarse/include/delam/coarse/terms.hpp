#pragma once
// The table of the model's energy terms: every output that lists the terms (the printed energy
// line, summary.json's energy_eV, the H5MD observables, the exported deck's thermo variables, the
// parity test) loops over kTerms, so a new term is one evaluator file + one row here + its test
// (docs/adding-a-term.md).
#include <array>
#include <string_view>

namespace delam::coarse {

/// Energy of every term, eV.
struct Energies {
  double bond = 0, improper = 0, wall = 0, indent = 0, adhesion = 0, edge_springs = 0, nuclei = 0;
  /// Sum of the terms in table order, eV.
  double potential() const;
};

/// One row of the term table.
struct TermInfo {
  std::string_view name;             ///< printed label and summary.json key (energy_eV.<name>)
  double Energies::*energy;          ///< its field
  std::string_view observable;       ///< H5MD observables/<observable>, eV
  std::string_view lammps_variable;  ///< equal-style variable of the exported deck (v_<...>), eV
  std::string_view lammps_command;   ///< the LAMMPS command that computes it there
};

/// In the order of the printed energy line (the exported deck's force order is its own).
inline constexpr std::array<TermInfo, 7> kTerms{{
    {"bond", &Energies::bond, "energy_bond", "e_bond", "bond_style harmonic"},
    {"improper", &Energies::improper, "energy_improper", "e_improper", "improper_style harmonic"},
    {"wall", &Energies::wall, "energy_wall", "e_wall", "fix wall/region harmonic"},
    {"indent", &Energies::indent, "energy_indent", "e_indent", "fix indent sphere"},
    {"adhesion", &Energies::adhesion, "energy_adhesion", "e_adhesion",
     "fix addforce (constant) or fix wall/lj126 (lj)"},
    {"edge_springs", &Energies::edge_springs, "energy_edge_springs", "e_edge",
     "fix spring/self xy"},
    {"nuclei", &Energies::nuclei, "energy_nuclei", "e_nuclei", "fix addforce on a group"},
}};

inline double Energies::potential() const {
  double sum = 0;
  for (const TermInfo& t : kTerms) sum += this->*t.energy;
  return sum;
}

}  // namespace delam::coarse
