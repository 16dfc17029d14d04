#pragma once
// Optional registration: the in-plane rigid motion (translation, small rotation about the
// origin) of one run that minimises its height difference to a reference over the common area.
#include <cstddef>

#include "delam/compare/height.hpp"

namespace delam::compare {

struct RegistrationOptions {
  double max_shift_A = 50;      ///< search range of the translation, each axis
  double max_rotation_deg = 5;  ///< search range of the rotation
};

/// x' = R(theta) x + t maps the moving run onto the reference.
struct RigidTransform {
  double tx_A = 0, ty_A = 0, theta_deg = 0;
  double rms_before_A = 0, rms_after_A = 0;  ///< height RMS difference over the common area
  std::size_t common_cells = 0;
};

/// Minimise mean (h_ref(p) - h_mov(T^-1 p))^2 over the reference cells where both are defined
/// (bilinear on the moving grid): a coarse-to-fine grid search (21 shifts per axis x 21 angles
/// per level, steps halved down to one cell and 0.5 degrees, on a subsample of <= 4000 cells)
/// refined by Nelder-Mead (<= 400 iterations) on every common cell. Requires >= 25 % overlap.
/// Bounded work: max_shift_A beyond the field's extent and max_rotation_deg beyond 180 (or NaN)
/// are refused (delam::Error naming --max-shift / --max-rotation and the limit).
void check_registration_options(const Grid& reference_grid, const RegistrationOptions& o);

RigidTransform register_fields(const HeightField& reference, const HeightField& moving,
                               const RegistrationOptions& o = {});

/// Apply x' = R x + t to the sheet's in-plane positions (and its reference positions).
void apply_transform(SheetState& sheet, const RigidTransform& t);

}  // namespace delam::compare
