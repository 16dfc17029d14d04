#include "delam/coarse/stability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "delam/coarse/constants.hpp"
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

StepBound step_bound(const scenario::Scenario& s) {
  const Constants k = derive_constants(s);
  scenario::SheetLattice lat;
  lat.a = k.lattice;
  lat.nx = 8;
  lat.ny = 8;
  lat.periodic = true;
  System sys;
  sys.topology = build_sheet_topology(lat);
  sys.model.bond = {k.k_s, k.lattice};
  sys.model.improper = {k.k_b, std::numbers::pi, scenario::BendingKernel::exact};
  sys.model.box = {
      {-lat.size_x() / 2, -lat.size_y() / 2, -10}, {lat.size_x() / 2, lat.size_y() / 2, 10}, true};
  const std::size_t count = static_cast<std::size_t>(lat.count());
  std::vector<Vec3> x0(count), xp(count), xm(count), fp(count), fm(count), v(count), hv(count);
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) x0[lat.index(i, j)] = lat.position(i, j, 0.0);
  // Power iteration with H v = -(F(x0 + e v) - F(x0 - e v)) / 2e; a start vector with in-plane
  // and out-of-plane, short- and long-wavelength content.
  for (std::size_t i = 0; i < count; ++i) {
    const double q = static_cast<double>(i);
    v[i] = {std::sin(1.7 * q + 0.3), std::cos(2.3 * q), std::sin(3.1 * q + 1.1)};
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
  StepBound b;
  b.lambda_sheet = lambda;
  b.lambda_wall = 2 * k.wall_epsilon;  // the wall's stiffness adds to the z diagonal
  if (s.coarse.adhesion == scenario::AdhesionKind::lj)  // and the lj wall's at its minimum:
    b.lambda_adhesion = 36 * std::pow(2.0, -1.0 / 3.0) * 2 * k.lj_epsilon /  // 57.1 eps
                        (k.lj_sigma * k.lj_sigma);                           // / sigma^2
  const double total = lambda + b.lambda_wall + b.lambda_adhesion;
  b.omega_max = std::sqrt(std::max(total, 0.0) * metal::ftm2v / k.mass);
  b.timestep = k.timestep;
  const double largest = std::max({b.lambda_sheet, b.lambda_wall, b.lambda_adhesion});
  b.dominant = largest == b.lambda_sheet  ? "the sheet's bonds and bending"
               : largest == b.lambda_wall ? "the substrate wall (wall_epsilon)"
                                          : "the lj adhesion's well";
  return b;
}

double max_angular_frequency(const scenario::Scenario& s) { return step_bound(s).omega_max; }

void check_timestep_stability(const scenario::Scenario& s) {
  const StepBound b = step_bound(s);
  const double omega_dt = b.omega_max * b.timestep;
  if (omega_dt < 2.0) return;
  // omega scales as 1/sqrt(m): stable with margin (omega dt <= 1.6) from this mass on (the key is
  // the c = 1 mass: the model's is c^2 times it).
  const double needed = s.coarse.mass * (omega_dt / 1.6) * (omega_dt / 1.6);
  throw InputError(
      s.source.string(), 0, "coarse.mass", fmt::format("{}", s.coarse.mass),
      fmt::format("timestep {} ps is unstable for {} layer(s) at this mass (omega_max dt = "
                  "{:.2f} >= 2); use coarse.mass >= {:.3g} g/mol or a smaller coarse.timestep",
                  b.timestep, s.sheet.layers, omega_dt, needed));
}

}  // namespace delam::coarse
