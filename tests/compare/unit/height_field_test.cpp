// Height fields on analytic sheets: the conformed level, exact linear interpolation, masking
// outside the sheet, periodic wrap, edge contraction, stress conversion, profiles.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"
#include "delam/common/error.hpp"
#include "delam/compare/profiles.hpp"
#include "delam/compare/surface.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::test {
namespace {

scenario::Scenario parse(const std::string& text) {
  return scenario::parse_scenario(text, "test-scenario");
}

TEST(HeightField, PlaneIsReproducedExactlyOnBothTriangulations) {
  const auto s = parse(scenario_text("plane", 30, 24, false));
  auto plane = [](double x, double y) { return 0.05 * x - 0.02 * y + 3.0; };
  for (bool graphene : {false, true}) {
    const compare::SheetState sh =
        graphene ? graphene_sheet(s, plane, 0) : coarse_sheet(s, plane, 0);
    const compare::Triangulation tri = compare::sheet_triangulation(sh, s);
    const compare::Grid g = compare::scenario_grid(s, sh, 5.0);
    const compare::HeightField f = compare::build_height_field(sh, tri, g, 0.0);
    std::size_t valid = 0;
    double worst = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const double h = f.h[g.index(i, j)];
        if (std::isnan(h)) continue;
        ++valid;
        worst = std::max(worst, std::abs(h - plane(g.x(i), g.y(j))));
      }
    EXPECT_LT(worst, 1e-9) << (graphene ? "graphene Delaunay" : "coarse lattice");
    // Every node inside the sheet's extent is covered (the outermost ring may lie outside it).
    EXPECT_GT(valid, static_cast<std::size_t>(0.85 * static_cast<double>(g.size()))) << tri.method;
    double h;
    ASSERT_TRUE(f.at(12.3, -7.7, h));
    EXPECT_NEAR(h, plane(12.3, -7.7), 1e-9);
  }
}

TEST(HeightField, ZConformedIsMeasuredAwayFromParticlesForEachModel) {
  const auto s = parse(
      scenario_text("zc", 40, 40, false, particle_table(-7.5, 0, 8) + particle_table(7.5, 0, 8)));
  auto f = [](double x, double y) {
    return std::max(tent(x, y, -75, 0, 40, 12), tent(x, y, 75, 0, 40, 12));
  };
  // CG ~1 A above the plane, model A ~2^(1/6) sigma, a sheet resting higher (still within the
  // contact distance of the substrate plane z = 0, where every delam frame puts it; a sheet
  // farther up is not attached: see Degenerate.* in hardening_test.cpp).
  for (double z0 : {0.9995, std::pow(2.0, 1.0 / 6.0), 1.4}) {
    const auto m = measure(coarse_sheet(s, f, z0), s);
    EXPECT_NEAR(m.conformed.z_A, z0, 1e-9);
    EXPECT_GT(m.conformed.contact_fraction, 0.5);
    EXPECT_NEAR(m.wrinkles.max_height_A, 80, 0.5);  // over the particle tops
    const auto mg = measure(graphene_sheet(s, f, z0), s);
    EXPECT_NEAR(mg.conformed.z_A, z0, 1e-9);
  }
  // A given level is used as is.
  compare::ConformedOptions o;
  o.fixed_A = 4.0;
  EXPECT_EQ(compare::measure_z_conformed(coarse_sheet(s, f, 1.0), s, o).z_A, 4.0);
}

TEST(HeightField, CellsOutsideAContractedSheetAreMaskedNotZero) {
  const auto s = parse(scenario_text("shrink", 30, 30, false));
  compare::SheetState sh = coarse_sheet(
      s, [](double, double) { return 0.0; }, 1.0);
  // Contract the sheet by 10 % about its centre: the outer ring of the grid is off the sheet.
  for (Vec3& p : sh.x) {
    p.x *= 0.9;
    p.y *= 0.9;
  }
  const auto m = measure(sh, s);
  const compare::Grid& g = m.field.grid;
  std::size_t masked = 0, zero_outside = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double h = m.field.h[g.index(i, j)];
      const bool outside = std::abs(g.x(i)) > 0.9 * 150 + 1 || std::abs(g.y(j)) > 0.9 * 150 + 1;
      if (outside && std::isnan(h)) ++masked;
      if (outside && !std::isnan(h)) ++zero_outside;
      if (!std::isnan(h)) {
        EXPECT_NEAR(h, 0, 1e-12);
      }
    }
  EXPECT_GT(masked, 200u);
  EXPECT_EQ(zero_outside, 0u);
  // Edge contraction: each edge moved inward by 10 % of its distance from the centre.
  const compare::EdgeReport e = compare::measure_edges(sh, s);
  ASSERT_TRUE(e.applicable);
  const auto lat = scenario::coarse_lattice(s);
  EXPECT_NEAR(e.contraction_nm[0], 0.1 * -e.nominal_A[0] / 10, 0.01);
  EXPECT_NEAR(e.contraction_nm[1], 0.1 * e.nominal_A[1] / 10, 0.01);
  EXPECT_NEAR(e.contraction_nm[2], 0.1 * -e.nominal_A[2] / 10, 0.01);
  EXPECT_NEAR(e.contraction_nm[3], 0.1 * lat.ymax() / 10, 0.03);
  double rx = 0;
  for (const Vec3& p : sh.reference) rx += p.x;
  rx /= static_cast<double>(sh.reference.size());
  EXPECT_NEAR(e.centroid_drift_x_nm, -0.1 * rx / 10, 1e-9)
      << "the lattice's own centroid scaled by 0.9";
  // A drift of the whole sheet shows as centroid drift and opposite edge changes.
  for (Vec3& p : sh.x) p.x += 12.0;
  const compare::EdgeReport d = compare::measure_edges(sh, s);
  EXPECT_NEAR(d.centroid_drift_x_nm - e.centroid_drift_x_nm, 1.2, 1e-9);
  EXPECT_NEAR(d.contraction_nm[0] - e.contraction_nm[0], 1.2, 1e-6);
  EXPECT_NEAR(d.contraction_nm[1] - e.contraction_nm[1], -1.2, 1e-6);
}

TEST(HeightField, PeriodicFieldIsContinuousAcrossTheSeam) {
  const auto s = parse(scenario_text("seam", 30, 26, true));
  for (bool graphene : {false, true}) {
    // A bump sitting on the x seam, periodic with the sheet's own period.
    const compare::SheetState probe = graphene
                                          ? graphene_sheet(s, [](double, double) { return 0.0; })
                                          : coarse_sheet(s, [](double, double) { return 0.0; });
    const double Lx = probe.box_lx;
    auto f = [Lx](double x, double y) {
      double v = 0;
      for (int k = -1; k <= 1; ++k) {
        const double dx = x - (Lx / 2 + k * Lx);
        v += 15 * std::exp(-(dx * dx + y * y) / (2 * 25.0 * 25.0));
      }
      return v;
    };
    const compare::SheetState sh = graphene ? graphene_sheet(s, f, 1.0) : coarse_sheet(s, f, 1.0);
    const auto m = measure(sh, s);
    const compare::Grid& g = m.field.grid;
    EXPECT_TRUE(g.periodic);
    EXPECT_NEAR(g.period_x(), Lx, 1e-9);
    EXPECT_EQ(m.field.valid_cells(), g.size()) << "a periodic sheet covers every cell";
    const double tol =
        graphene ? 0.05 : 0.5;  // linear interpolation of a 25 A Gaussian on 1.4 / 5 A triangles
    double worst = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i : {0, 1, g.nx - 2, g.nx - 1})
        worst = std::max(worst, std::abs(m.field.h[g.index(i, j)] - f(g.x(i), g.y(j))));
    EXPECT_LT(worst, tol);
    // Off-grid samples on both sides of the seam agree with the analytic field.
    double h1, h2;
    ASSERT_TRUE(m.field.at(Lx / 2 - 0.3, 4.0, h1));
    ASSERT_TRUE(m.field.at(-Lx / 2 + 0.3, 4.0, h2));
    EXPECT_NEAR(h1, f(Lx / 2 - 0.3, 4.0), tol);
    EXPECT_NEAR(h2, f(-Lx / 2 + 0.3, 4.0), tol);
    ASSERT_TRUE(m.field.at(Lx / 2 + 7.0, 4.0, h1));  // beyond the cell: wrapped
    EXPECT_NEAR(h1, f(-Lx / 2 + 7.0, 4.0), tol);
  }
}

TEST(HeightField, StressTraceAndSigmaZzFromStressPerAtom) {
  const auto s = parse(scenario_text("stress", 20, 20, false));
  compare::SheetState sh = coarse_sheet(
      s, [](double, double) { return 0.0; }, 1.0);
  // S = sigma V: a field linear in x, sigma_zz a hundredth of the trace.
  const double V = sh.atom_volume_A3;
  EXPECT_DOUBLE_EQ(V, 12.5 * 3.0);
  for (const Vec3& p : sh.x) {
    const double tr_GPa = 1.0 + 0.01 * p.x;
    const double bar = tr_GPa * 1e4 * V;
    sh.stress.push_back({0.6 * bar, 0.39 * bar, 0.01 * bar, 5.0, 6.0, 7.0});
  }
  const compare::Triangulation tri = compare::sheet_triangulation(sh, s);
  const compare::Grid g = compare::scenario_grid(s, sh, 5.0);
  const compare::HeightField f = compare::build_height_field(sh, tri, g, 1.0);
  ASSERT_TRUE(f.has_stress);
  for (int i = 2; i < g.nx - 2; ++i) {
    const std::size_t k = g.index(i, g.ny / 2);
    EXPECT_NEAR(f.trace_GPa[k], 1.0 + 0.01 * g.x(i), 1e-9);
    EXPECT_NEAR(f.szz_GPa[k], 0.01 * (1.0 + 0.01 * g.x(i)), 1e-11);
  }
  const compare::WrinkleMetrics w = compare::measure_wrinkles(f, s);
  const compare::StressSummary st = compare::summarize_stress(f, w, 2.5);
  ASSERT_TRUE(st.available);
  EXPECT_NEAR(st.sigma_zz_over_trace_rms, 0.01, 1e-9);
  EXPECT_NEAR(st.sigma_zz_over_trace_max, 0.01, 1e-9);
  EXPECT_NEAR(st.trace_min_GPa, 1.0 + 0.01 * g.x(0), 0.05);
}

TEST(Profiles, ParallelAndPerpendicularThroughAParticlePair) {
  const auto s = parse(
      scenario_text("pair", 40, 40, false, particle_table(-5, 2, 4) + particle_table(7, -3, 4)));
  auto plane = [](double x, double y) { return 0.01 * x + 0.03 * y + 2; };
  const compare::SheetState sh = coarse_sheet(s, plane, 0);
  const auto m = measure(sh, s);
  const auto lines = compare::default_profile_lines(s, m.field.grid);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].name, "parallel_0_1");
  EXPECT_EQ(lines[1].name, "perpendicular_0_1");
  // The parallel line passes through both centres; the perpendicular one through their midpoint.
  const double L = std::hypot(120.0, -50.0);
  EXPECT_NEAR(lines[0].ux, 120 / L, 1e-12);
  EXPECT_NEAR(lines[0].cx, 10, 1e-9);
  EXPECT_NEAR(lines[0].cy, -5, 1e-9);
  EXPECT_NEAR(lines[0].ux * lines[1].ux + lines[0].uy * lines[1].uy, 0, 1e-12);
  const compare::Profile p = compare::sample_profile(m.field, lines[0], 2.5);
  ASSERT_GT(p.s_nm.size(), 100u);
  std::size_t on = 0;
  for (std::size_t k = 0; k < p.s_nm.size(); ++k) {
    if (std::isnan(p.h_A[k])) continue;
    ++on;
    EXPECT_NEAR(p.h_A[k] + m.conformed.z_A, plane(p.x_nm[k] * 10, p.y_nm[k] * 10), 1e-9);
  }
  EXPECT_GT(on, p.s_nm.size() * 8 / 10);
  // A line from the command line.
  const auto l = compare::line_from_points_nm("line1", -10, 0, 10, 0);
  EXPECT_NEAR(l.half, 100, 1e-12);
  EXPECT_THROW(compare::line_from_points_nm("bad", 1, 1, 1, 1), Error);
}

}  // namespace
}  // namespace delam::test
