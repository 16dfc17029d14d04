#pragma once
// The paper's wrinkle metrics on a height field (definitions in docs/compare.md):
//   delamination mask h > threshold with particle caps excluded, delaminated fraction, max height,
//   height at the centre of the particle group (Fig. 5i, LaTeX numbering);
//   ridges = the skeleton of the mask split at junctions (length, max/mean height, FWHM, angle);
//   ridges leaving each particle's footprint (Fig. 1h) and the particle pairs ridges join;
//   for each wrinkle nucleus (Fig. 2) the wrinkle grown beyond its end: mu, nu, xi,
//   joined/avoiding.
#include <array>
#include <cstdint>
#include <vector>

#include "delam/compare/height.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::compare {

struct WrinkleOptions {
  double threshold_A = 2.0;          ///< delamination threshold h_thr (the paper's 2 A)
  double min_ridge_length_nm = 2.0;  ///< skeleton spurs and fragments shorter than this are dropped
  double nucleus_margin_nm =
      -1;  ///< lateral halo of a nucleus left out of its wrinkle; < 0: measured
};

struct Ridge {
  double length_nm = 0;
  double max_height_A = 0,
         mean_height_A = 0;  ///< of the crest (cross-section peaks, exact sampling)
  double fwhm_nm = 0;        ///< median FWHM of cross-sections; NaN when no cross-section resolves
  int fwhm_samples = 0;
  double angle_deg = 0;                   ///< principal axis, degrees from +x in [0, 180)
  std::vector<std::array<int, 2>> cells;  ///< grid (i, j) along the ridge, in order
  std::array<int, 2> particle{-1, -1};    ///< particle footprint at each end (-1: none)
  std::array<int, 2> junction{-1, -1};    ///< junction at each end (-1: none)
  bool loop = false;
  std::array<double, 2> start_A{}, end_A{};  ///< end positions (x, y), A
};

struct NucleusResult {
  bool grown = false;       ///< a delaminated region extends beyond the nucleus end
  double mu_nm = 0;         ///< (tip - base) along the nucleus direction (from -> to)
  double nu_nm = 0;         ///< |(tip - base) across it|
  double nu_signed_nm = 0;  ///< across component, positive to the left of from -> to
  double xi_nm = 0;         ///< sqrt(mu^2 + nu^2)
  double base_x_A = 0, base_y_A = 0, tip_x_A = 0, tip_y_A = 0;
  double margin_nm = 0;   ///< lateral halo excluded with the nucleus
  std::size_t cells = 0;  ///< cells of its wrinkle
};

struct WrinkleMetrics {
  double threshold_A = 2;
  double delaminated_fraction = 0;  ///< delaminated cells / sheet cells, both outside the caps
  double delaminated_area_nm2 = 0;
  double max_height_A = 0;
  double center_height_A = 0;  ///< h at the centroid of the particle centres (origin if none)
  double center_x_A = 0, center_y_A = 0;
  std::vector<std::uint8_t> delaminated;  ///< per cell: h > threshold outside the caps
  std::vector<std::uint8_t> caps;         ///< per cell: inside a particle footprint
  std::vector<std::int32_t> skeleton;     ///< per cell: ridge index + 1, -1 junction, 0 none
  std::vector<Ridge> ridges;
  std::vector<int> ridges_per_particle;          ///< scenario particle order
  std::vector<std::array<int, 2>> joined_pairs;  ///< (i < j), sorted
  std::vector<NucleusResult> nuclei;             ///< scenario nucleus order
  bool nuclei_joined = false;  ///< every nucleus's wrinkle in one connected region
  std::vector<std::array<int, 2>> nuclei_joined_pairs;
  std::vector<std::int32_t> nucleus_region;  ///< per cell: nucleus index + 1 of its wrinkle, 0 none
};

WrinkleMetrics measure_wrinkles(const HeightField& field, const scenario::Scenario& s,
                                const WrinkleOptions& options = {});

}  // namespace delam::compare
