#include "delam/coarse/constants.hpp"

#include <cmath>

#include "delam/scenario/lattice.hpp"

namespace delam::coarse {

Constants derive_constants(const scenario::Scenario& s) {
  const scenario::CoarseParams& p = s.coarse;
  const double c = p.coarsening, c2 = c * c;
  const int n = s.sheet.layers;
  Constants k;
  k.coarsening = c;
  k.layers = n;
  k.lattice = scenario::coarse_lattice(s).a;
  k.k_s = n * p.k_stretch;
  k.k_b = static_cast<double>(n) * n * n * p.k_bend;
  // Per particle = per area sqrt(3) a'^2 / 2: x c^2, so that the sheet's areal density, drag,
  // loads and substrate stiffness per area are those of the c = 1 sheet.
  k.mass = c2 * p.mass;
  k.damping = c2 * p.damping;
  k.adhesion_force = c2 * p.adhesion_force;
  k.lj_epsilon = c2 * p.adhesion_lj_epsilon;
  k.lj_sigma = p.adhesion_lj_sigma;
  k.lj_cutoff = p.adhesion_lj_cutoff;
  k.approach_force = c2 * p.approach_force;
  k.wall_epsilon = c2 * p.wall_epsilon;
  k.wall_cutoff = p.wall_cutoff;
  k.indent_k = c2 * p.indent_k;
  k.edge_spring_k = c2 * p.edge_spring_k;
  for (const scenario::Nucleus& nu : s.nuclei) k.nucleus_force.push_back(c2 * nu.force);
  k.stress_area = c2 * p.stress_area;
  k.stress_volume = k.stress_area * p.layer_thickness * n;
  // The highest bond and bending frequencies scale as sqrt(k / (c^2 m)) = 1/c: the step grows by
  // c and the protocol's snapshot interval and step cap stay the same physical time.
  k.timestep = c * p.timestep;
  k.snapshot_interval =
      std::max<std::int64_t>(1, std::llround(static_cast<double>(p.snapshot_interval) / c));
  k.max_steps = static_cast<std::int64_t>(std::ceil(static_cast<double>(p.max_steps) / c));
  k.carbons_per_particle = c2 * scenario::lj_carbons_per_particle(s);
  if (p.adhesion == scenario::AdhesionKind::constant && p.adhesion_force > 0)
    k.rest_height = k.wall_cutoff - k.adhesion_force / (2 * k.wall_epsilon);
  return k;
}

scenario::Scenario coarsened(const scenario::Scenario& s) {
  const Constants k = derive_constants(s);
  scenario::Scenario out = s;
  scenario::CoarseParams& p = out.coarse;
  p.coarsening = 1;
  p.lattice = k.lattice;
  p.mass = k.mass;
  p.damping = k.damping;
  p.adhesion_force = k.adhesion_force;
  p.adhesion_lj_epsilon = k.lj_epsilon;
  p.approach_force = k.approach_force;
  p.wall_epsilon = k.wall_epsilon;
  p.indent_k = k.indent_k;
  p.edge_spring_k = k.edge_spring_k;
  p.stress_area = k.stress_area;
  p.timestep = k.timestep;
  p.snapshot_interval = k.snapshot_interval;
  p.max_steps = k.max_steps;
  for (std::size_t i = 0; i < out.nuclei.size(); ++i) out.nuclei[i].force = k.nucleus_force[i];
  return out;
}

}  // namespace delam::coarse

namespace delam::coarse {

Resolution resolution(const scenario::Scenario& s) {
  const Constants k = derive_constants(s);
  Resolution r;
  double radius = 0, width = 0;
  for (const scenario::Particle& p : s.particles)
    radius = radius == 0 ? p.radius_A() : std::min(radius, p.radius_A());
  for (const scenario::Nucleus& n : s.nuclei)
    width = width == 0 ? 2 * n.half_width_A() : std::min(width, 2 * n.half_width_A());
  r.spacings_per_radius = radius / k.lattice;
  r.spacings_per_nucleus = width / k.lattice;
  // Per-area loads are c-invariant: evaluate them at the c = 1 lattice.
  const double a1 = s.coarse.lattice, area = std::sqrt(3.0) / 2 * a1 * a1;
  const double kappa = std::sqrt(3.0) * k.k_b;
  double l = 0;
  if (s.coarse.adhesion == scenario::AdhesionKind::constant && s.coarse.adhesion_force > 0) {
    l = std::cbrt(kappa / (s.coarse.adhesion_force / area));
  } else if (s.coarse.adhesion == scenario::AdhesionKind::lj) {
    const double s6 = std::pow(s.coarse.adhesion_lj_sigma / s.coarse.adhesion_lj_cutoff, 6);
    const double gamma = s.coarse.adhesion_lj_epsilon * (1 - 4 * s6 + 4 * s6 * s6) / area;
    l = std::sqrt(kappa / gamma);
  }
  r.wrinkle_width_A = 2 * l;
  r.spacings_per_wrinkle = r.wrinkle_width_A / k.lattice;
  return r;
}

}  // namespace delam::coarse
