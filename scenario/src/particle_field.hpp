#pragma once
#include <vector>

#include "delam/scenario/lattice.hpp"
#include "delam/scenario/scenario.hpp"
#include "delam/scenario/toml_reader.hpp"

namespace delam::scenario {

/// Append round(density * area) particles placed by random sequential addition (splitmix64
/// stream from `seed`, so the same file gives the same field on every machine). Each new centre
/// keeps min_separation_nm from every field particle and does not overlap listed ones.
void place_particle_field(TomlTable& table, const ParticleField& field, const SheetLattice& lat,
                          std::vector<Particle>& particles);

}  // namespace delam::scenario
