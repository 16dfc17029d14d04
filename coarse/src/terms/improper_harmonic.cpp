#include "delam/coarse/terms/improper_harmonic.hpp"

#include <algorithm>
#include <cmath>

namespace delam::coarse {
namespace {

constexpr double kSmall = 0.001;  // LAMMPS improper_harmonic.cpp SMALL

struct QuadForces {
  double energy;
  Vec3 fi, fj, fk, fl;
};

// LAMMPS kernel: chi = acos(c) with c as in the header; dE/dc uses sin(chi) clamped at SMALL
// and the c formula uses 1 - c1^2, 1 - c2^2 clamped at SMALL, as LAMMPS does.
QuadForces lammps_kernel(const ImproperHarmonic& p, const Vec3& u, const Vec3& w, const Vec3& t) {
  const double uu = dot(u, u), ww = dot(w, w), tt = dot(t, t);
  const double ru = 1 / std::sqrt(uu), rw = 1 / std::sqrt(ww), rt = 1 / std::sqrt(tt);
  const double c0 = dot(u, t) * ru * rt;
  const double c1 = dot(u, w) * ru * rw;
  const double c2 = -dot(t, w) * rt * rw;
  const double q1 = std::max(1 - c1 * c1, kSmall), q2 = std::max(1 - c2 * c2, kSmall);
  const double s12 = 1 / std::sqrt(q1 * q2);
  const double c = std::clamp((c1 * c2 + c0) * s12, -1.0, 1.0);
  const double s = std::max(std::sqrt(1 - c * c), kSmall);
  const double domega = std::acos(c) - p.chi0;
  const double g = -2 * p.k * domega / s;  // dE/dc
  // dc = A0 dc0 + A1 dc1 + A2 dc2
  const double a0 = s12, a1 = s12 * c2 + c * c1 / q1, a2 = s12 * c1 + c * c2 / q2;
  const Vec3 dc0_du = (ru * rt) * t - (c0 / uu) * u, dc0_dt = (ru * rt) * u - (c0 / tt) * t;
  const Vec3 dc1_du = (ru * rw) * w - (c1 / uu) * u, dc1_dw = (ru * rw) * u - (c1 / ww) * w;
  const Vec3 dc2_dt = -(rt * rw) * w - (c2 / tt) * t, dc2_dw = -(rt * rw) * t - (c2 / ww) * w;
  const Vec3 gu = a0 * dc0_du + a1 * dc1_du;
  const Vec3 gw = a1 * dc1_dw + a2 * dc2_dw;
  const Vec3 gt = a0 * dc0_dt + a2 * dc2_dt;
  QuadForces out;
  out.energy = p.k * domega * domega;
  out.fi = -g * gu;
  out.fj = g * (gu + gw);
  out.fk = -g * (gw - gt);
  out.fl = -g * gt;
  return out;
}

// Exact kernel: signed dihedral phi of I-J-K-L (b1 = x_J - x_I = -u, b2 = w, b3 = t),
// chi = |phi|, with the Blondel-Karplus gradient of phi (J. Comput. Chem. 17, 1132 (1996)).
QuadForces exact_kernel(const ImproperHarmonic& p, const Vec3& u, const Vec3& w, const Vec3& t) {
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
  QuadForces out;
  out.energy = p.k * dchi * dchi;
  out.fi = -de_dphi * dphi_di;
  out.fj = -de_dphi * dphi_dj;
  out.fk = -de_dphi * dphi_dk;
  out.fl = -de_dphi * dphi_dl;
  return out;
}

}  // namespace

double improper_angle(const ImproperHarmonic& p, const Vec3& xi, const Vec3& xj, const Vec3& xk,
                      const Vec3& xl) {
  const Vec3 u = xi - xj, w = xk - xj, t = xl - xk;
  if (p.kernel == scenario::BendingKernel::exact) {
    const Vec3 m = cross(-u, w), n = cross(w, t);
    return std::abs(std::atan2(norm(w) * dot(-u, n), dot(m, n)));
  }
  const double c0 = dot(u, t) / (norm(u) * norm(t)), c1 = dot(u, w) / (norm(u) * norm(w));
  const double c2 = -dot(t, w) / (norm(t) * norm(w));
  const double q1 = std::max(1 - c1 * c1, kSmall), q2 = std::max(1 - c2 * c2, kSmall);
  return std::acos(std::clamp((c1 * c2 + c0) / std::sqrt(q1 * q2), -1.0, 1.0));
}

double compute_impropers(const ImproperHarmonic& p, std::span<const Quad> quads, const SimBox& box,
                         std::span<const Vec3> x, const Accumulators& acc) {
  const bool virial = !acc.virial.empty(), per_atom = !acc.energy.empty();
  const bool exact = p.kernel == scenario::BendingKernel::exact;
  double energy = 0;
  for (const Quad& q : quads) {
    const Vec3 u = box.delta(x[q.i], x[q.j]);
    const Vec3 w = box.delta(x[q.k], x[q.j]);
    const Vec3 t = box.delta(x[q.l], x[q.k]);
    const QuadForces r = exact ? exact_kernel(p, u, w, t) : lammps_kernel(p, u, w, t);
    energy += r.energy;
    acc.force[q.i] += r.fi;
    acc.force[q.j] += r.fj;
    acc.force[q.k] += r.fk;
    acc.force[q.l] += r.fl;
    if (virial) {
      const Vec3 tw = t + w;
      const Virial v{0.25 * (u.x * r.fi.x + w.x * r.fk.x + tw.x * r.fl.x),
                     0.25 * (u.y * r.fi.y + w.y * r.fk.y + tw.y * r.fl.y),
                     0.25 * (u.z * r.fi.z + w.z * r.fk.z + tw.z * r.fl.z),
                     0.25 * (u.x * r.fi.y + w.x * r.fk.y + tw.x * r.fl.y),
                     0.25 * (u.x * r.fi.z + w.x * r.fk.z + tw.x * r.fl.z),
                     0.25 * (u.y * r.fi.z + w.y * r.fk.z + tw.y * r.fl.z)};
      for (int idx : {q.i, q.j, q.k, q.l})
        for (int c = 0; c < 6; ++c) acc.virial[idx][c] += v[c];
    }
    if (per_atom)
      for (int idx : {q.i, q.j, q.k, q.l}) acc.energy[idx] += 0.25 * r.energy;
  }
  return energy;
}

}  // namespace delam::coarse
