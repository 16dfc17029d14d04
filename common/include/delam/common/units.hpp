#pragma once
// LAMMPS "metal" unit constants, as set by LAMMPS' Update::set_units("metal") (src/update.cpp).
// Lengths A, energies eV, time ps, mass g/mol, force eV/A, stress/pressure bar.

namespace delam::metal {
/// Force*time/mass -> velocity: (eV/A) ps / (g/mol) -> A/ps.
inline constexpr double ftm2v = 1.0 / 1.0364269e-4;
/// Mass*velocity^2 -> energy: (g/mol)(A/ps)^2 -> eV.
inline constexpr double mvv2e = 1.0364269e-4;
/// Energy/volume -> pressure: eV/A^3 -> bar.
inline constexpr double nktv2p = 1.6021765e6;
/// Boltzmann constant, eV/K.
inline constexpr double boltz = 8.617343e-5;
/// bar -> GPa.
inline constexpr double bar_to_GPa = 1.0e-4;
}  // namespace delam::metal
