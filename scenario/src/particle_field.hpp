#pragma once
#include <vector>

#include "delam/scenario/lattice.hpp"
#include "delam/scenario/scenario.hpp"
#include "delam/scenario/toml_reader.hpp"

namespace delam::scenario {

/// Append round(density * area) particles placed by random sequential addition (splitmix64
/// stream from `seed`, so the same file gives the same field on every machine). Each new centre
/// keeps min_separation_nm from every field particle and does not overlap listed ones.
/// Upper bound on the number of points at least `s` nm apart in a wx x wy nm rectangle (open:
/// Groemer's bound 2 wx wy / (sqrt3 s^2) + (wx + wy) / s + 1) or on a wx x wy torus (periodic:
/// 2 wx wy / (sqrt3 s^2), the hexagonal packing density).
double particle_field_packing_limit(double wx, double wy, double s, bool periodic);

/// Refuses (TomlTable::fail on density_per_um2) a request above that bound before placing any.
void place_particle_field(TomlTable& table, const ParticleField& field, const SheetLattice& lat,
                          std::vector<Particle>& particles);

}  // namespace delam::scenario
