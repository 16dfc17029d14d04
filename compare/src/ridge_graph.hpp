// Internal to delam_compare: the ridge graph of measure_wrinkles -- the skeleton of the
// delaminated region (Zhang-Suen thinning) split into segments between junctions, particle
// footprints and free ends.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "wrinkle_grid.hpp"

namespace delam::compare::detail {

/// One skeleton path between two ends (junction node, particle footprint or free end); cells in
/// path order.
struct Segment {
  std::vector<std::array<int, 2>> cells;
  std::array<int, 2> node{-1, -1};      ///< junction node at each end
  std::array<int, 2> particle{-1, -1};  ///< particle at each end
  bool loop = false;
  double length_A = 0;
};

/// The segments and the junction nodes they meet at.
struct Graph {
  std::vector<Segment> segments;
  std::vector<std::vector<std::array<int, 2>>> junctions;  ///< cells of each junction node
  std::vector<int> junction_particle;                      ///< particle a junction node touches, -1
};

/// Zhang-Suen thinning of mask (grid size, 1 = in); periodic grids wrap across the seams.
std::vector<std::uint8_t> skeletonize(const Grid& g, const std::vector<std::uint8_t>& mask);

/// Split the skeleton into segments between junctions (cells with >= 3 skeleton neighbours,
/// clustered), particle footprints (near_particle: particle index per cell, -1) and free ends.
Graph build_graph(const Topo& t, const std::vector<std::uint8_t>& skel,
                  const std::vector<int>& near_particle);

/// Merge segments through junctions that join exactly two of them (thinning staircases).
void dissolve_two_way_junctions(const Topo& t, Graph& G);

/// A segment's length, A: its smoothed cell path, plus, at junction-terminated ends, the step to
/// the junction's nearest cell.
double segment_length(const Topo& t, const Graph& G, const Segment& S);

}  // namespace delam::compare::detail
