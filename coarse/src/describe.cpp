// `delam scenario check`'s coarse-model lines: the derived constants, the step bound and the
// resolution figures (docs/coarsening.md).
#include <fmt/format.h>

#include "delam/coarse/constants.hpp"
#include "delam/coarse/stability.hpp"

namespace delam::coarse {

std::vector<std::string> describe_coarse_model(const scenario::Scenario& s) {
  const Constants k = derive_constants(s);
  const double c = k.coarsening, c2 = c * c;
  std::vector<std::string> out;
  out.push_back(fmt::format(
      "coarse model: coarsening c = {:g}, lattice a' = c a = {:g} A ([coarse] keys are the c = 1 "
      "values; per-particle ones x c^2 = {:g})",
      c, k.lattice, c2));
  out.push_back(fmt::format("  k_s = n k_stretch = {:g} eV/A^2, k_b = n^3 k_bend = {:g} eV/rad^2",
                            k.k_s, k.k_b));
  out.push_back(fmt::format(
      "  per particle (x c^2): mass {:g} g/mol, damping {:g} eV ps/A^2, adhesion_force {:g} eV/A, "
      "adhesion_lj_epsilon {:g} eV, wall_epsilon {:g} eV/A^2, indent_k {:g} eV/A^3, "
      "edge_spring_k {:g} eV/A^2, stress_area {:g} A^2 (stress volume {:g} A^3)",
      k.mass, k.damping, k.adhesion_force, k.lj_epsilon, k.wall_epsilon, k.indent_k,
      k.edge_spring_k, k.stress_area, k.stress_volume));
  if (k.approach_force > 0)
    out.push_back(fmt::format(
        "  approach stage (x c^2): {:g} eV/A down on every particle with the lj wall to the "
        "criterion, then removed and the pure lj model run to the criterion",
        k.approach_force));
  for (std::size_t q = 0; q < k.nucleus_force.size(); ++q)
    out.push_back(fmt::format("  nucleus {} force (x c^2): {:g} eV/A", q + 1, k.nucleus_force[q]));
  out.push_back(fmt::format(
      "  time (x c, physical time kept): timestep {:g} ps, snapshot_interval {} steps ({:g} ps), "
      "max_steps {} ({:g} ps)",
      k.timestep, k.snapshot_interval, static_cast<double>(k.snapshot_interval) * k.timestep,
      k.max_steps, static_cast<double>(k.max_steps) * k.timestep));
  const StepBound b = step_bound(s);
  out.push_back(fmt::format(
      "  time step set by {}: omega_max dt = {:.3f} (stable below 2); Hessian eigenvalues per "
      "particle: sheet {:.4g}, wall {:.4g}, lj adhesion {:.4g} eV/A^2",
      b.dominant, b.omega_max * b.timestep, b.lambda_sheet, b.lambda_wall, b.lambda_adhesion));
  const Resolution r = resolution(s);
  std::string figures = "  resolution (lattice spacings a' per feature):";
  if (r.spacings_per_radius > 0)
    figures += fmt::format(" {:.2f} per smallest particle radius (limit {:g});",
                           r.spacings_per_radius, kMinSpacingsPerRadius);
  if (r.spacings_per_nucleus > 0)
    figures += fmt::format(" {:.2f} per narrowest nucleus width (limit {:g});",
                           r.spacings_per_nucleus, kMinSpacingsPerNucleus);
  if (r.wrinkle_width_A > 0)
    figures += fmt::format(
        " {:.2f} per expected wrinkle width {:.1f} nm (2 l, l = bending / adhesion length; limit "
        "{:g})",
        r.spacings_per_wrinkle, r.wrinkle_width_A / 10, kMinSpacingsPerWrinkle);
  out.push_back(figures);
  auto warn = [&](double v, double limit, const char* what) {
    if (v > 0 && v < limit)
      out.push_back(fmt::format(
          "warning: {:.2f} lattice spacings per {} is below the limit {:g} (docs/coarsening.md): "
          "results that depend on it may differ from a finer lattice's; use a smaller "
          "coarse.coarsening",
          v, what, limit));
  };
  warn(r.spacings_per_radius, kMinSpacingsPerRadius, "particle radius");
  warn(r.spacings_per_nucleus, kMinSpacingsPerNucleus, "nucleus width");
  warn(r.spacings_per_wrinkle, kMinSpacingsPerWrinkle, "expected wrinkle width");
  return out;
}

}  // namespace delam::coarse
