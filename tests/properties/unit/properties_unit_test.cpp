// delam properties, unit: the analysis arithmetic against analytic inputs, the CG's closed-form
// lattice properties against the native virtual experiments, and the calibrate round trip.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delam/common/error.hpp"
#include "delam/properties/analysis.hpp"
#include "delam/properties/experiments.hpp"
#include "delam/properties/properties.hpp"
#include "delam/scenario/scenario.hpp"
#include "support.hpp"

namespace delam::properties {
namespace {

scenario::Scenario builtin() {
  return scenario::parse_scenario(scenario::builtin_two_particles_toml(), "<built-in>");
}

ExperimentOptions quick() {
  ExperimentOptions o;
  o.coarse_cell = 8;
  o.coarse_tubes = {48, 64, 96, 128};
  return o;
}

TEST(PropertiesAnalysis, StencilRecoversAQuadraticFormWithResidualStress) {
  // W(e) = sigma . G + 1/2 G.C.G with the Green strain G = e + e^2/2 (what a stressed cell does)
  const double c11 = 21.0, c22 = 19.0, c12 = 7.0, sx = 0.3, sy = -0.2, d = 1e-3;
  auto w = [&](double ex, double ey) {
    const double gx = ex + ex * ex / 2, gy = ey + ey * ey / 2;
    return sx * gx + sy * gy + 0.5 * c11 * gx * gx + 0.5 * c22 * gy * gy + c12 * gx * gy;
  };
  auto pts = strain_stencil(d);
  for (auto& p : pts) p.energy_per_area = w(p.exx, p.eyy);
  const auto c = elastic_from_stencil(pts, d);
  EXPECT_NEAR(c.c11, c11, 2e-3 * c11);
  EXPECT_NEAR(c.c22, c22, 2e-3 * c22);
  EXPECT_NEAR(c.c12, c12, 2e-3 * c12);
  // the first difference carries the cubic term of 1/2 C G^2: error C d^2 / 2
  EXPECT_NEAR(c.sigma_xx, sx, c11 * d * d);
  EXPECT_NEAR(c.sigma_yy, sy, c22 * d * d);
}

TEST(PropertiesAnalysis, BendingFitRecoversKappaAndQuartic) {
  std::vector<BendingPoint> pts;
  for (double r : {4.0, 6.0, 8.0, 12.0, 20.0}) {
    const double u = 1 / (2 * r * r);
    pts.push_back({r, 1.4 * u - 3.0 * u * u, 0, ""});
  }
  const auto f = fit_bending(pts);
  EXPECT_NEAR(f.kappa, 1.4, 1e-10);
  EXPECT_NEAR(f.quartic, -3.0, 1e-7);
  EXPECT_LT(f.rms_residual, 1e-12);
  EXPECT_GT(f.rms_residual_linear, 1e-6);  // the one-term fit cannot take the u^2 term
  EXPECT_NEAR(f.small_radius_deviation, -3.0 / (2 * 16) / 1.4, 1e-9);
}

TEST(PropertiesAnalysis, LjWallCurveGivesItsClosedFormWorkHeightAndRange) {
  const double eps = 0.04, sigma = 1.0, rc = 25.0, rho = 0.3946;
  std::vector<AdhesionPoint> curve;
  for (double h = 0.85; h <= 27.0; h += (h < 1.6 ? 0.002 : 0.05))
    curve.push_back({h, rho * lj126_wall(h, eps, sigma, rc)});
  const auto a = analyse_adhesion(curve);
  ASSERT_TRUE(a.finite);
  // parabola through the lowest samples, 0.002 A apart
  EXPECT_NEAR(a.work, rho * lj126_wall_depth(eps, sigma, rc), 1e-6 * a.work);
  EXPECT_NEAR(a.equilibrium_height, std::pow(2.0, 1.0 / 6), 5e-5);
  // E = E_min / 10 where 4 (s^12 - s^6) = -0.1: s^6 = (1 - sqrt(1 - 0.1)) / 2
  const double s6 = (1 - std::sqrt(0.9)) / 2;
  EXPECT_NEAR(a.range, sigma / std::pow(s6, 1.0 / 6) - std::pow(2.0, 1.0 / 6), 2e-3);
}

TEST(PropertiesAnalysis, ConstantForceHasNoFiniteWorkAndAHeightForAnyWork) {
  const double f = 0.001, ap = 21.65;
  std::vector<AdhesionPoint> curve;
  for (double h = 0.5; h <= 40; h += 0.25)
    curve.push_back({h, (f * h + (h < 1 ? (1 - h) * (1 - h) : 0.0)) / ap});
  const auto a = analyse_adhesion(curve);
  EXPECT_FALSE(a.finite);
  EXPECT_NEAR(a.tail_slope, f / ap, 1e-12);
  const double h = height_for_work(curve, a, 0.0158);
  EXPECT_NEAR(f * h / ap - a.minimum, 0.0158, 1e-12);  // beyond the wall E = F h / A_p
  EXPECT_GT(h, 300.0);  // far beyond the samples: extrapolated along the straight line
}

TEST(PropertiesAnalysis, LjDepthClosedFormIsTheMinimumOfTheShiftedWall) {
  for (double rc : {2.5, 4.0, 25.0}) {
    double emin = 0;
    for (double z = 0.9; z < rc; z += 1e-5) emin = std::min(emin, lj126_wall(z, 0.3, 1.0, rc));
    EXPECT_NEAR(-emin, lj126_wall_depth(0.3, 1.0, rc), 1e-9) << "rc " << rc;
  }
}

TEST(PropertiesAnalysis, LjParametersGiveTheTargetWorkInClosedForm) {
  // the calibrated wall per CG particle: depth / A_p = Gamma, minimum at h0
  for (double rc : {25.0, 4.0}) {
    Calibration c;
    lj_parameters_for(0.0158, 1.1225, rc, 21.65, c);
    EXPECT_NEAR(c.lj_sigma * std::pow(2.0, 1.0 / 6), 1.1225, 1e-12);
    EXPECT_NEAR(lj126_wall_depth(c.lj_epsilon, c.lj_sigma, c.lj_cutoff) / 21.65, 0.0158, 1e-14);
    double emin = 0, hmin = 0;
    for (double z = 0.9; z < 2.0; z += 1e-5) {
      const double e = lj126_wall(z, c.lj_epsilon, c.lj_sigma, c.lj_cutoff);
      if (e < emin) emin = e, hmin = z;
    }
    EXPECT_NEAR(-emin / 21.65, 0.0158, 1e-9);
    EXPECT_NEAR(hmin, 1.1225, 2e-5);
  }
}

TEST(CoarseProperties, ElasticConstantsEqualTheTriangularLatticeClosedForm) {
  for (int layers : {1, 3}) {
    auto s = builtin();
    s.sheet.layers = layers;
    s.coarse.k_stretch = 13.0;
    s.coarse.lattice = 4.2;
    const auto ex = coarse_elastic(s, quick());
    const auto cf = triangular_spring_lattice(layers * 13.0);
    EXPECT_NEAR(ex.constants.c11, cf.c11, 0.01 * cf.c11);
    EXPECT_NEAR(ex.constants.c22, cf.c22, 0.01 * cf.c22);
    EXPECT_NEAR(ex.constants.c12, cf.c12, 0.01 * cf.c12);
    EXPECT_NEAR(ex.constants.young(), 4 * layers * 13.0 / std::sqrt(3.0), 0.01 * cf.young());
    EXPECT_NEAR(ex.constants.poisson_xy(), 1.0 / 3, 0.01 / 3);
  }
}

TEST(CoarseProperties, BendingRigidityOfCylindersEqualsSqrt3KbClosedForm) {
  for (int layers : {1, 2}) {
    auto s = builtin();
    s.sheet.layers = layers;
    s.coarse.k_bend = 0.7;
    const auto ex = coarse_bending(s, quick());
    const double kappa = triangular_dihedral_kappa(layers * layers * layers * 0.7);
    EXPECT_NEAR(ex.fit.kappa, kappa, 0.01 * kappa) << "layers " << layers;
    // the relaxed cylinders are the rolled lattice: R close to n a / 2 pi
    EXPECT_NEAR(ex.points.front().radius, 48 * 5.0 / (2 * M_PI), 0.01 * 48 * 5.0 / (2 * M_PI));
  }
}

TEST(CoarseProperties, E2DPoissonKappaAndAdhesionPerAreaAreInvariantUnderCoarsening) {
  // coarsening = c: a' = c a and every per-particle constant x c^2 (coarse::derive_constants);
  // the continuum sheet is the same, so the virtual experiments on the coarsened cell (the same
  // particle counts, c times larger) give the c = 1 values. Tolerances: E2D and nu 1e-6
  // relative (the strained cells are self-similar in c); kappa 1e-4 and the cylinder radius 1e-5
  // (a rolled cell of radius R stretches by ~k_b / (k_s R^2), and R grows with c: measured
  // 5.5e-6 at c = 2 and 2.8e-5 at c = 4 on kappa).
  auto at = [](double c) {
    auto s = builtin();
    s.coarse.coarsening = c;
    return s;
  };
  const auto el1 = coarse_elastic(at(1), quick());
  const auto be1 = coarse_bending(at(1), quick());
  std::vector<double> h;
  for (double x = 0.5; x <= 40; x += 0.1) h.push_back(x);
  const auto ad1 = coarse_adhesion(at(1), h);
  for (double c : {2.0, 4.0}) {
    const auto el = coarse_elastic(at(c), quick());
    const auto be = coarse_bending(at(c), quick());
    const auto ad = coarse_adhesion(at(c), h);
    EXPECT_NEAR(el.constants.young(), el1.constants.young(), 1e-6 * el1.constants.young())
        << "c " << c;
    EXPECT_NEAR(el.constants.poisson_xy(), el1.constants.poisson_xy(), 1e-6) << "c " << c;
    EXPECT_NEAR(be.fit.kappa, be1.fit.kappa, 1e-4 * be1.fit.kappa) << "c " << c;
    EXPECT_NEAR(ad.analysis.tail_slope, ad1.analysis.tail_slope, 1e-9 * ad1.analysis.tail_slope)
        << "c " << c;
    EXPECT_NEAR(ad.analysis.equilibrium_height, ad1.analysis.equilibrium_height, 1e-7) << "c " << c;
    // the cells really are coarser: c times the c = 1 cylinder radius
    EXPECT_NEAR(be.points.front().radius, c * be1.points.front().radius,
                1e-5 * c * be1.points.front().radius);
  }
  // and the closed form the properties report prints is the same derive_constants value
  EXPECT_NEAR(el1.constants.young(), 4 * 20.0 / std::sqrt(3.0), 0.01 * 4 * 20.0 / std::sqrt(3.0));
}

TEST(CoarseProperties, AdhesionOfThePapersConstantForceIsAStraightLineWithoutFiniteWork) {
  auto s = builtin();
  std::vector<double> h;
  for (double x = 0.5; x <= 40; x += 0.1) h.push_back(x);
  const auto ex = coarse_adhesion(s, h);
  EXPECT_FALSE(ex.analysis.finite);
  const double ap = coarse_particle_area(s);
  EXPECT_NEAR(ex.analysis.tail_slope, s.coarse.adhesion_force / ap, 1e-12);
  // minimum where the harmonic wall balances the force: h0 = r_c - F / (2 eps)
  EXPECT_NEAR(ex.analysis.equilibrium_height,
              s.coarse.wall_cutoff - s.coarse.adhesion_force / (2 * s.coarse.wall_epsilon), 1e-7);
}

TEST(Calibrate, RoundTripMatchesTheTargetsE2DKappaAndWork) {
  test::TempDir dir("delam-calibrate");
  // a target as a properties.json (AIREBO-like values)
  const double e2d = 17.4, kappa = 0.968, work = 0.01578, h0 = 1.1225;
  nlohmann::json p = {
      {"format", "delam-properties"},
      {"version", 1},
      {"models",
       {{"A",
         {{"elastic", {{"E2D_eV_per_A2", e2d}, {"poisson_xy", 0.361}, {"C11_eV_per_A2", 20.0}}},
          {"bending", {{"kappa_eV", kappa}}},
          {"adhesion",
           {{"work_of_adhesion_eV_per_A2", work},
            {"equilibrium_height_A", h0},
            {"range_A", 0.72}}}}}}}};
  test::write_text(dir / "properties.json", p.dump());
  auto s = builtin();
  PropertiesOptions o;
  o.experiments = quick();
  o.quiet = true;
  std::ostringstream log;
  const auto c = calibrate(s, "A", dir / "cal.toml", dir / "properties.json", o, log);
  // the written file carries the agreed [coarse] keys
  const toml::table t = toml::parse_file((dir / "cal.toml").string());
  const auto* co = t["coarse"].as_table();
  ASSERT_NE(co, nullptr);
  EXPECT_EQ((*co)["adhesion"].value<std::string>(), "lj");
  const double ks = *(*co)["k_stretch"].value<double>(), kb = *(*co)["k_bend"].value<double>();
  const double eps = *(*co)["adhesion_lj_epsilon"].value<double>();
  const double sigma = *(*co)["adhesion_lj_sigma"].value<double>();
  const double rc = *(*co)["adhesion_lj_cutoff"].value<double>();
  EXPECT_EQ(t["name"].value<std::string>(), s.name + "-calibrated-A");
  // round trip: the CG experiments on the written values reproduce the target to 1 %
  auto cal = s;
  cal.coarse.k_stretch = ks;
  cal.coarse.k_bend = kb;
  EXPECT_NEAR(coarse_elastic(cal, quick()).constants.young(), e2d, 0.01 * e2d);
  EXPECT_NEAR(coarse_bending(cal, quick()).fit.kappa, kappa, 0.01 * kappa);
  // the lj work of adhesion in closed form (until the lj term is in coarse/)
  EXPECT_NEAR(lj126_wall_depth(eps, sigma, rc) / coarse_particle_area(s), work, 0.01 * work);
  EXPECT_NEAR(sigma * std::pow(2.0, 1.0 / 6), h0, 1e-9);
  EXPECT_EQ(rc, s.atomistic.lj.cutoff);
  EXPECT_NEAR(c.work, work, 0.01 * work);  // its own check includes the harmonic substrate wall
  // the approach stage: model A's press_force per C atom x the C atoms one CG particle stands for
  // (0.001 eV/A x 8.543 for the paper's monolayer at a = 5 A)
  const double push = *(*co)["approach_force"].value<double>();
  EXPECT_DOUBLE_EQ(push, s.atomistic.protocol.press_force * scenario::lj_carbons_per_particle(s));
  EXPECT_NEAR(push, 0.008543, 1e-6);
  // the written file is a scenario the reader accepts, with the stage in it
  EXPECT_DOUBLE_EQ(scenario::read_scenario(dir / "cal.toml").coarse.approach_force, push);
  EXPECT_NE(log.str().find("Poisson"), std::string::npos);
  // never overwrites
  EXPECT_THROW(calibrate(s, "A", dir / "cal.toml", dir / "properties.json", o, log), Error);
}

TEST(Calibrate, RefusesAPropertiesFileWithoutTheTarget) {
  test::TempDir dir("delam-calibrate");
  test::write_text(dir / "p.json", R"({"format": "delam-properties", "version": 1, "models": {}})");
  PropertiesOptions o;
  std::ostringstream log;
  EXPECT_THROW(calibrate(builtin(), "B", dir / "x.toml", dir / "p.json", o, log), InputError);
  test::write_text(dir / "q.json", R"({"format": "other", "version": 1})");
  EXPECT_THROW(calibrate(builtin(), "A", dir / "x.toml", dir / "q.json", o, log), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.toml"));
}

TEST(PropertiesRegistry, EveryModelThePropertiesCommandAcceptsHasExperiments) {
  // a model registry row with in_properties but no experiments row would be accepted by
  // --models and then measure nothing
  EXPECT_EQ(models_with_experiments(), known_models());
}

TEST(PropertiesRegistry, RunsOnlyTheRequestedRowsWithOneProgressLinePerExperiment) {
  PropertiesOptions o;
  o.models = {"coarse"};
  o.experiments = quick();
  test::TempDir work("delam-properties-rows");
  std::ostringstream log;
  const auto out = compute_properties(builtin(), o, work.path(), log);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].model, "coarse");
  EXPECT_EQ(out[0].elastic.size(), 1u);
  EXPECT_TRUE(out[0].bending && out[0].adhesion);
  const std::string text = log.str();
  EXPECT_NE(text.find("coarse: elastic constants (ETA"), std::string::npos) << text;
  EXPECT_NE(text.find("coarse: bending (cylinders) (ETA"), std::string::npos) << text;
  // the last experiment completes the plan: no ETA on it
  EXPECT_NE(text.find("coarse: adhesion curve\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("AIREBO"), std::string::npos) << text;
}

TEST(PropertiesRegistry, AtomisticRowsRefuseAMultilayerSheetBeforeAnyLammpsWork) {
  auto s = builtin();
  s.sheet.layers = 2;
  for (const char* model : {"A", "B"}) {
    PropertiesOptions o;
    o.models = {model};
    o.quiet = true;
    test::TempDir work("delam-properties-layers");
    std::ostringstream log;
    try {
      compute_properties(s, o, work.path(), log);
      ADD_FAILURE() << model << ": a bilayer was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("sheet.layers = 2"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_empty(work.path())) << model;
  }
}

}  // namespace
}  // namespace delam::properties
