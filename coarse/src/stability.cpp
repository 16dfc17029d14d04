#include "delam/coarse/stability.hpp"

#include <fmt/format.h>

#include <cmath>

#include "delam/coarse/model.hpp"
#include "delam/common/error.hpp"
#include "delam/common/units.hpp"

namespace delam::coarse {
namespace {

// Internal forces of the patch (bonds + exact bending), eV/A.
void internal_forces(const System& sys, std::span<const Vec3> x, std::span<Vec3> f) {
  std::fill(f.begin(), f.end(), Vec3{});
  const Accumulators acc{f, {}, {}};
  compute_bonds(sys.model.bond, sys.topology.bonds, sys.model.box, x, acc);
  compute_impropers(sys.model.improper, sys.topology.quads, sys.model.box, x, acc);
}

}  // namespace

double max_angular_frequency(const scenario::Scenario& s) {
  scenario::SheetLattice lat;
  lat.a = s.coarse.lattice;
  lat.nx = 8;
  lat.ny = 8;
  lat.periodic = true;
  System sys;
  sys.topology = build_sheet_topology(lat);
  const int n = s.sheet.layers;
  sys.model.bond = {n * s.coarse.k_stretch, s.coarse.lattice};
  sys.model.improper = {static_cast<double>(n) * n * n * s.coarse.k_bend, 3.14159265358979323846,
                        scenario::BendingKernel::exact};
  sys.model.box = {
      {-lat.size_x() / 2, -lat.size_y() / 2, -10}, {lat.size_x() / 2, lat.size_y() / 2, 10}, true};
  const std::size_t count = static_cast<std::size_t>(lat.count());
  std::vector<Vec3> x0(count), xp(count), xm(count), fp(count), fm(count), v(count), hv(count);
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) x0[lat.index(i, j)] = lat.position(i, j, 0.0);
  // Power iteration with H v = -(F(x0 + e v) - F(x0 - e v)) / 2e; a start vector with in-plane
  // and out-of-plane, short- and long-wavelength content.
  for (std::size_t i = 0; i < count; ++i) {
    const double k = static_cast<double>(i);
    v[i] = {std::sin(1.7 * k + 0.3), std::cos(2.3 * k), std::sin(3.1 * k + 1.1)};
  }
  double lambda = 0;
  const double eps = 1e-6;
  for (int it = 0; it < 300; ++it) {
    double vn = 0;
    for (const Vec3& vi : v) vn += dot(vi, vi);
    vn = std::sqrt(vn);
    for (Vec3& vi : v) vi *= 1 / vn;
    for (std::size_t i = 0; i < count; ++i) {
      xp[i] = x0[i] + eps * v[i];
      xm[i] = x0[i] - eps * v[i];
    }
    internal_forces(sys, xp, fp);
    internal_forces(sys, xm, fm);
    double rayleigh = 0;
    for (std::size_t i = 0; i < count; ++i) {
      hv[i] = (-0.5 / eps) * (fp[i] - fm[i]);
      rayleigh += dot(v[i], hv[i]);
    }
    lambda = rayleigh;
    v = hv;
  }
  lambda += 2 * s.coarse.wall_epsilon;  // the wall's stiffness adds to the z diagonal
  if (s.coarse.adhesion == scenario::AdhesionKind::lj)  // and the lj wall's at its minimum:
    lambda += 36 * std::pow(2.0, -1.0 / 3.0) * 2 * s.coarse.adhesion_lj_epsilon /  // 57.1 eps
              (s.coarse.adhesion_lj_sigma * s.coarse.adhesion_lj_sigma);           // / sigma^2
  return std::sqrt(std::max(lambda, 0.0) * metal::ftm2v / s.coarse.mass);
}

void check_timestep_stability(const scenario::Scenario& s) {
  const double omega_dt = max_angular_frequency(s) * s.coarse.timestep;
  if (omega_dt < 2.0) return;
  // omega scales as 1/sqrt(m): stable with margin (omega dt <= 1.6) from this mass on.
  const double needed = s.coarse.mass * (omega_dt / 1.6) * (omega_dt / 1.6);
  throw InputError(
      s.source.string(), 0, "coarse.mass", fmt::format("{}", s.coarse.mass),
      fmt::format("timestep {} ps is unstable for {} layer(s) at this mass (omega_max dt = "
                  "{:.2f} >= 2); use coarse.mass >= {:.3g} g/mol or a smaller coarse.timestep",
                  s.coarse.timestep, s.sheet.layers, omega_dt, needed));
}

}  // namespace delam::coarse
