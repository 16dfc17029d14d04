// Internal to delam_atomistic: the pieces of the LAMMPS files shared by the system/substrate
// files (deck.cpp) and the protocol (protocol_lmp.cpp).
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>
#include <vector>

#include "delam/atomistic/setup.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::atomistic::detail {

/// Model A (the LJ wall) rather than model B (frozen Si).
bool model_a(const AtomisticSetup& set);

/// A sphere in LAMMPS expressions: centre x, y (images follow the possibly relaxed box: lx,
/// ly), z and radius (A), and its label (particleN, particleN_imageM).
struct SphereExpr {
  std::string x, y;
  double z, r;
  std::string label;
};

/// Every sphere (primaries, then periodic images) as LAMMPS expressions.
std::vector<SphereExpr> sphere_exprs(const AtomisticSetup& set);

/// The opening comment lines of every generated file: what it is, the scenario and the delam
/// version.
void header(fmt::memory_buffer& b, const scenario::Scenario& s, std::string_view what);

/// Comment lines on the frame (A, origin at the sheet centre, x = armchair, substrate plane
/// z = 0) and the particles' centres and radii.
void frame_comment(fmt::memory_buffer& b, const scenario::Scenario& s, const AtomisticSetup& set);

}  // namespace delam::atomistic::detail
