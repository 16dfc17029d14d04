#pragma once
// Evaluator of the bending term: the physics of one quadruplet (no loop, no storage, no tally),
// called by the reference driver and by the lattice kernel (docs/adding-a-term.md).
#include <algorithm>
#include <cmath>

#include "delam/coarse/terms/fast_math.hpp"
#include "delam/common/vec3.hpp"
#include "delam/scenario/scenario.hpp"

namespace delam::coarse {

/// Bending (LAMMPS improper_style harmonic): E = k (chi - chi0)^2 per quadruplet (I, J, K, L).
/// chi is the angle LAMMPS computes: with u = x_I - x_J, w = x_K - x_J, t = x_L - x_K,
///   c = (c1 c2 + c0) / sqrt((1 - c1^2)(1 - c2^2)),  c0 = cos(u, t), c1 = cos(u, w),
///   c2 = -cos(t, w),  chi = acos(c)
/// which equals the unsigned dihedral angle I-J-K-L (flat sheet: chi = pi).
/// k in eV/rad^2 (the paper's k_b = n^3 k_b*), chi0 in rad (pi for the sheet).
/// Kernels: `lammps` clamps 1 - c1^2, 1 - c2^2 and sin(chi) at 0.001 exactly as LAMMPS does, so
/// its force is not -grad E within |chi - pi| < 0.001 rad; `exact` uses the signed dihedral phi
/// (chi = |phi|) and its analytic gradient, so F = -grad E everywhere off degenerate triangles.
struct ImproperHarmonic {
  double k = 0;
  double chi0 = 3.14159265358979323846;
  scenario::BendingKernel kernel = scenario::BendingKernel::lammps;
};

/// LAMMPS improper_harmonic.cpp SMALL: the clamp of 1 - c1^2, 1 - c2^2 and sin(chi).
inline constexpr double kImproperSmall = 0.001;

/// Forces on I, J, K, L (eV/A; they sum to zero) and the energy (eV) of one quadruplet.
struct QuadForce {
  double energy;
  Vec3 fi, fj, fk, fl;
};

/// LAMMPS kernel on u = x_I - x_J, w = x_K - x_J, t = x_L - x_K (A, minimum image applied):
/// dE/dc = -2 k (chi - chi0) / max(sin chi, SMALL) through dc = A0 dc0 + A1 dc1 + A2 dc2.
/// Acos: LibmAcos (reference) or SeriesAcos (vectorizable, lattice kernel).
template <class Acos = LibmAcos>
[[gnu::always_inline]] inline QuadForce evaluate_lammps(const ImproperHarmonic& p, const Vec3& u,
                                                        const Vec3& w, const Vec3& t) {
  const double uu = dot(u, u), ww = dot(w, w), tt = dot(t, t);
  const double ru = 1 / std::sqrt(uu), rw = 1 / std::sqrt(ww), rt = 1 / std::sqrt(tt);
  const double c0 = dot(u, t) * ru * rt;
  const double c1 = dot(u, w) * ru * rw;
  const double c2 = -dot(t, w) * rt * rw;
  const double q1 = std::max(1 - c1 * c1, kImproperSmall),
               q2 = std::max(1 - c2 * c2, kImproperSmall);
  const double s12 = 1 / std::sqrt(q1 * q2);
  const double c = std::clamp((c1 * c2 + c0) * s12, -1.0, 1.0);
  const double s = std::max(std::sqrt(1 - c * c), kImproperSmall);
  const double domega = Acos::acos(c) - p.chi0;
  const double g = -2 * p.k * domega / s;  // dE/dc
  const double a0 = s12, a1 = s12 * c2 + c * c1 / q1, a2 = s12 * c1 + c * c2 / q2;
  const Vec3 dc0_du = (ru * rt) * t - (c0 / uu) * u, dc0_dt = (ru * rt) * u - (c0 / tt) * t;
  const Vec3 dc1_du = (ru * rw) * w - (c1 / uu) * u, dc1_dw = (ru * rw) * u - (c1 / ww) * w;
  const Vec3 dc2_dt = -(rt * rw) * w - (c2 / tt) * t, dc2_dw = -(rt * rw) * t - (c2 / ww) * w;
  const Vec3 gu = a0 * dc0_du + a1 * dc1_du;
  const Vec3 gw = a1 * dc1_dw + a2 * dc2_dw;
  const Vec3 gt = a0 * dc0_dt + a2 * dc2_dt;
  return {p.k * domega * domega, -g * gu, g * (gu + gw), -g * (gw - gt), -g * gt};
}

/// Exact kernel: signed dihedral phi of I-J-K-L (b1 = x_J - x_I = -u, b2 = w, b3 = t),
/// chi = |phi|, with the Blondel-Karplus gradient of phi (J. Comput. Chem. 17, 1132 (1996)).
/// Scalar only (atan2).
[[gnu::always_inline]] inline QuadForce evaluate_exact(const ImproperHarmonic& p, const Vec3& u,
                                                       const Vec3& w, const Vec3& t) {
  const Vec3 b1 = -u, b2 = w, b3 = t;
  const Vec3 m = cross(b1, b2), n = cross(b2, b3);
  const double b2n = norm(b2);
  const double phi = std::atan2(b2n * dot(b1, n), dot(m, n));
  const double chi = std::abs(phi);
  const double dchi = chi - p.chi0;
  const double de_dphi = 2 * p.k * dchi * (phi < 0 ? -1.0 : 1.0);
  const Vec3 dphi_di = (-b2n / dot(m, m)) * m;
  const Vec3 dphi_dl = (b2n / dot(n, n)) * n;
  const double p1 = dot(b1, b2) / (b2n * b2n), p3 = dot(b3, b2) / (b2n * b2n);
  const Vec3 dphi_dj = -(1 + p1) * dphi_di + p3 * dphi_dl;
  const Vec3 dphi_dk = p1 * dphi_di - (1 + p3) * dphi_dl;
  return {p.k * dchi * dchi, -de_dphi * dphi_di, -de_dphi * dphi_dj, -de_dphi * dphi_dk,
          -de_dphi * dphi_dl};
}

/// The quadruplet with the parameters' kernel (scalar path).
[[gnu::always_inline]] inline QuadForce evaluate(const ImproperHarmonic& p, const Vec3& u,
                                                 const Vec3& w, const Vec3& t) {
  return p.kernel == scenario::BendingKernel::exact ? evaluate_exact(p, u, w, t)
                                                    : evaluate_lammps(p, u, w, t);
}

/// chi of one quadruplet (rad), as the chosen kernel defines it.
inline double improper_angle(const ImproperHarmonic& p, const Vec3& xi, const Vec3& xj,
                             const Vec3& xk, const Vec3& xl) {
  const Vec3 u = xi - xj, w = xk - xj, t = xl - xk;
  if (p.kernel == scenario::BendingKernel::exact) {
    const Vec3 m = cross(-u, w), n = cross(w, t);
    return std::abs(std::atan2(norm(w) * dot(-u, n), dot(m, n)));
  }
  const double c0 = dot(u, t) / (norm(u) * norm(t)), c1 = dot(u, w) / (norm(u) * norm(w));
  const double c2 = -dot(t, w) / (norm(t) * norm(w));
  const double q1 = std::max(1 - c1 * c1, kImproperSmall),
               q2 = std::max(1 - c2 * c2, kImproperSmall);
  return std::acos(std::clamp((c1 * c2 + c0) / std::sqrt(q1 * q2), -1.0, 1.0));
}

}  // namespace delam::coarse
