// The wrinkle metrics on analytic fields: Gaussian ridges give back their height, width, length
// and angle within one grid spacing; a star of k ridges from a particle gives k; joined and
// separate particle pairs; avoiding and joined nucleus pairs with mu, nu, xi; registration.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"
#include "delam/common/error.hpp"
#include "delam/compare/registration.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::test {
namespace {

constexpr double kSpacing = 5.0;              // A, the default grid = the CG lattice
constexpr double kFwhm = 2.3548200450309493;  // FWHM / sigma of a Gaussian

scenario::Scenario parse(const std::string& text) {
  return scenario::parse_scenario(text, "test-scenario");
}

struct RidgeCase {
  double angle_deg, length_A, offset_A;
};

class GaussianRidge : public ::testing::TestWithParam<RidgeCase> {};

TEST_P(GaussianRidge, GivesBackHeightWidthLengthAndAngle) {
  const RidgeCase c = GetParam();
  const auto s = parse(scenario_text("ridge", 50, 50, false));
  const double a = c.angle_deg * M_PI / 180, H = 18, sigma = 12;
  const double ax = -c.length_A / 2 * std::cos(a) + c.offset_A,
               ay = -c.length_A / 2 * std::sin(a) + 2 * c.offset_A;
  const double bx = c.length_A / 2 * std::cos(a) + c.offset_A,
               by = c.length_A / 2 * std::sin(a) + 2 * c.offset_A;
  for (bool graphene : {false, true}) {
    SCOPED_TRACE(graphene ? "graphene honeycomb (Delaunay)" : "coarse lattice");
    const auto m = measure(graphene ? graphene_sheet(s, gaussian_ridge(ax, ay, bx, by, H, sigma))
                                    : coarse_sheet(s, gaussian_ridge(ax, ay, bx, by, H, sigma)),
                           s);
    ASSERT_EQ(m.wrinkles.ridges.size(), 1u);
    const compare::Ridge& r = m.wrinkles.ridges[0];
    EXPECT_NEAR(r.length_nm * 10, c.length_A, kSpacing);
    EXPECT_NEAR(r.max_height_A, H, graphene ? 0.1 : 0.5);  // linear interpolation on 5 A triangles
    EXPECT_NEAR(r.mean_height_A, H, 0.5);
    EXPECT_NEAR(r.fwhm_nm * 10, kFwhm * sigma, kSpacing);
    EXPECT_NEAR(r.fwhm_nm * 10, kFwhm * sigma, 0.06 * kFwhm * sigma) << "and in fact within 6 %";
    double dang = std::abs(r.angle_deg - std::fmod(c.angle_deg + 180, 180));
    dang = std::min(dang, 180 - dang);
    EXPECT_LT(dang, 1.5);
    // The delaminated region is the capsule where h > 2 A.
    const double rt = sigma * std::sqrt(2 * std::log(H / 2.0));
    const double area = 2 * rt * c.length_A + M_PI * rt * rt;
    const double sheet = static_cast<double>(m.field.valid_cells()) * 25.0;
    EXPECT_NEAR(m.wrinkles.delaminated_fraction, area / sheet, 0.1 * area / sheet);
    EXPECT_TRUE(m.wrinkles.joined_pairs.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(Orientations, GaussianRidge,
                         ::testing::Values(RidgeCase{0, 150, 0}, RidgeCase{0, 300, 1.7},
                                           RidgeCase{16.7, 209, 0}, RidgeCase{30, 80, 1.7},
                                           RidgeCase{45, 300, 1.7}, RidgeCase{77, 150, 0},
                                           RidgeCase{90, 300, 1.7}, RidgeCase{135, 150, 1.7}),
                         [](const ::testing::TestParamInfo<RidgeCase>& p) {
                           return fmt::format("a{}_L{}_{}", static_cast<int>(p.param.angle_deg),
                                              static_cast<int>(p.param.length_A), p.index);
                         });

class Star : public ::testing::TestWithParam<int> {};

TEST_P(Star, KRidgesLeaveTheParticle) {
  const int k = GetParam();
  const auto s = parse(scenario_text("star", 50, 50, false, particle_table(0.3, -0.2, 4.0)));
  auto f = [&](double x, double y) {
    double v = tent(x, y, 3, -2, 20, 12);
    for (int m = 0; m < k; ++m) {
      const double a = 2 * M_PI * m / k + 0.3;
      v = std::max(
          v, gaussian_ridge(3, -2, 3 + 180 * std::cos(a), -2 + 180 * std::sin(a), 12, 9)(x, y));
    }
    return v;
  };
  const auto m = measure(coarse_sheet(s, f), s);
  ASSERT_EQ(m.wrinkles.ridges_per_particle.size(), 1u);
  EXPECT_EQ(m.wrinkles.ridges_per_particle[0], k);
  EXPECT_EQ(m.wrinkles.ridges.size(), static_cast<std::size_t>(k));
  for (const compare::Ridge& r : m.wrinkles.ridges) {
    EXPECT_TRUE(r.particle[0] == 0 || r.particle[1] == 0);
    // From the footprint (cap + one cell) to the tip: 180 - 20 - 5 A, plus the rounded end.
    EXPECT_NEAR(r.length_nm * 10, 180 - 25, 2 * kSpacing);
    EXPECT_GT(r.max_height_A, 12) << "a ridge climbs the particle's tent";
    EXPECT_NEAR(r.fwhm_nm * 10, kFwhm * 9, kSpacing);
  }
  EXPECT_NEAR(m.wrinkles.center_height_A, 40, 0.5)
      << "the centre of a one-particle group is its top";
}

INSTANTIATE_TEST_SUITE_P(Arms, Star, ::testing::Values(1, 2, 3, 4, 5, 6));

TEST(ParticlePairs, ARidgeJoinsTwoParticlesAndLeavesTheThirdAlone) {
  const auto s = parse(
      scenario_text("pairs", 50, 30, false,
                    particle_table(-8, 0, 4) + particle_table(8, 0, 4) + particle_table(0, 9, 3)));
  auto f = [&](double x, double y) {
    const double v = std::max(
        {tent(x, y, -80, 0, 20, 10), tent(x, y, 80, 0, 20, 10), tent(x, y, 0, 90, 15, 10)});
    return std::max(v, gaussian_ridge(-80, 0, 80, 0, 10, 9)(x, y));
  };
  for (bool graphene : {false, true}) {
    const auto m = measure(graphene ? graphene_sheet(s, f) : coarse_sheet(s, f), s);
    EXPECT_EQ(m.wrinkles.joined_pairs, (std::vector<std::array<int, 2>>{{0, 1}}));
    EXPECT_EQ(m.wrinkles.ridges_per_particle, (std::vector<int>{1, 1, 0}));
    EXPECT_NEAR(m.wrinkles.center_height_A, f(0, 30), 0.3);
  }
  // Without the ridge the particles are not joined.
  auto g = [&](double x, double y) {
    return std::max(
        {tent(x, y, -80, 0, 20, 10), tent(x, y, 80, 0, 20, 10), tent(x, y, 0, 90, 15, 10)});
  };
  const auto m = measure(coarse_sheet(s, g), s);
  EXPECT_TRUE(m.wrinkles.joined_pairs.empty());
  EXPECT_EQ(m.wrinkles.ridges_per_particle, (std::vector<int>{0, 0, 0}));
}

TEST(ParticlePairs, ChainThroughAJunctionJoinsEveryPairOnIt) {
  // A "Y" of ridges meeting at (0, 20) from three particles.
  const auto s = parse(scenario_text(
      "y", 50, 50, false,
      particle_table(-10, -5, 3) + particle_table(10, -5, 3) + particle_table(0, 15, 3)));
  auto f = [&](double x, double y) {
    double v = std::max(
        {tent(x, y, -100, -50, 15, 8), tent(x, y, 100, -50, 15, 8), tent(x, y, 0, 150, 15, 8)});
    for (auto [px, py] : {std::pair{-100.0, -50.0}, std::pair{100.0, -50.0}, std::pair{0.0, 150.0}})
      v = std::max(v, gaussian_ridge(px, py, 0, 20, 10, 8)(x, y));
    return v;
  };
  const auto m = measure(coarse_sheet(s, f), s);
  EXPECT_EQ(m.wrinkles.joined_pairs, (std::vector<std::array<int, 2>>{{0, 1}, {0, 2}, {1, 2}}));
  EXPECT_EQ(m.wrinkles.ridges_per_particle, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(m.wrinkles.ridges.size(), 3u) << "three ridges split at the junction";
}

TEST(Nuclei, OffsetWrinklesAreAnAvoidingPairWithMuNuXi) {
  const auto s =
      parse(scenario_text("nuclei", 80, 40, false,
                          nucleus_table(-30, -4, -10, -4, 1.5) + nucleus_table(30, 4, 10, 4, 1.5)));
  for (bool graphene : {false, true}) {
    const auto m = measure(graphene ? graphene_sheet(s, nucleus_pair_field(false))
                                    : coarse_sheet(s, nucleus_pair_field(false)),
                           s);
    ASSERT_EQ(m.wrinkles.nuclei.size(), 2u);
    EXPECT_FALSE(m.wrinkles.nuclei_joined);
    EXPECT_TRUE(m.wrinkles.nuclei_joined_pairs.empty());
    // The tip is the far end of the delaminated region: the crest end (60, -25) plus the
    // threshold radius r_t of the 10 A, sigma 9 A ridge, along the wrinkle.
    const double rt = 9 * std::sqrt(2 * std::log(10 / 2.0)), dir = std::atan2(15.0, 160.0);
    const double mu = (160 + rt * std::cos(dir)) / 10, nu = (15 + rt * std::sin(dir)) / 10;
    for (const compare::NucleusResult& n : m.wrinkles.nuclei) {
      EXPECT_TRUE(n.grown);
      EXPECT_NEAR(n.mu_nm, mu, kSpacing / 10);
      EXPECT_NEAR(n.nu_nm, nu, kSpacing / 10);
      EXPECT_NEAR(n.xi_nm, std::hypot(mu, nu), kSpacing / 10);
      EXPECT_NEAR(n.xi_nm, std::hypot(n.mu_nm, n.nu_nm), 1e-12);
      EXPECT_GT(n.nu_signed_nm, 0) << "both wrinkles veer to their left";
    }
  }
}

TEST(Nuclei, MergedWrinklesAreJoined) {
  const auto s =
      parse(scenario_text("nuclei", 80, 40, false,
                          nucleus_table(-30, -4, -10, -4, 1.5) + nucleus_table(30, 4, 10, 4, 1.5)));
  const auto m = measure(coarse_sheet(s, nucleus_pair_field(true)), s);
  EXPECT_TRUE(m.wrinkles.nuclei_joined);
  EXPECT_EQ(m.wrinkles.nuclei_joined_pairs, (std::vector<std::array<int, 2>>{{0, 1}}));
  // Each wrinkle reaches the meeting point (0, 0) (its geodesic half of the merged region).
  for (const compare::NucleusResult& n : m.wrinkles.nuclei) {
    EXPECT_NEAR(n.xi_nm, std::hypot(10.0, 4.0), 1.0);
  }
  // A nucleus with nothing beyond its end has no wrinkle.
  auto only_nuclei = [](double x, double y) {
    return std::max(gaussian_ridge(-300, -40, -100, -40, 15, 9)(x, y),
                    gaussian_ridge(300, 40, 100, 40, 15, 9)(x, y));
  };
  const auto none = measure(coarse_sheet(s, only_nuclei), s);
  for (const compare::NucleusResult& n : none.wrinkles.nuclei) {
    EXPECT_LT(n.xi_nm, 2.5) << "only the nucleus's own rounded end (r_t ~ 2 nm) lies beyond it";
  }
  EXPECT_FALSE(none.wrinkles.nuclei_joined);
}

TEST(Registration, AShiftedAndRotatedCopyIsRegisteredBack) {
  const auto s = parse(scenario_text("reg", 40, 40, false));
  // An asymmetric landscape.
  auto f = [](double x, double y) {
    return 12 * std::exp(-((x - 40) * (x - 40) + (y + 25) * (y + 25)) / 800.0) +
           gaussian_ridge(-120, -60, 30, 90, 8, 10)(x, y) +
           5 * std::exp(-((x + 90) * (x + 90) + (y - 80) * (y - 80)) / 300.0);
  };
  const double tx = 7.3, ty = -4.6, theta = 1.7;  // A, A, degrees
  const double th = theta * M_PI / 180;
  // The moving run is the same surface seen in a frame rotated by -theta and shifted by -t.
  auto moved = [&](double x, double y) {
    const double px = std::cos(th) * x - std::sin(th) * y + tx,
                 py = std::sin(th) * x + std::cos(th) * y + ty;
    return f(px, py);
  };
  for (bool graphene : {false, true}) {
    const compare::SheetState ref = graphene ? graphene_sheet(s, f) : coarse_sheet(s, f);
    compare::SheetState mov = graphene ? graphene_sheet(s, moved) : coarse_sheet(s, moved);
    const auto a = measure(ref, s), b = measure(mov, s);
    compare::RegistrationOptions ro;
    ro.max_shift_A = 20;
    ro.max_rotation_deg = 3;
    const compare::RigidTransform t = compare::register_fields(a.field, b.field, ro);
    EXPECT_NEAR(t.tx_A, tx, 0.5);
    EXPECT_NEAR(t.ty_A, ty, 0.5);
    EXPECT_NEAR(t.theta_deg, theta, 0.2);
    EXPECT_GT(t.rms_before_A, 0.5);
    EXPECT_LT(t.rms_after_A, 0.2);
    compare::apply_transform(mov, t);
    const auto c = measure(mov, s);
    double worst = 0;
    for (std::size_t k = 0; k < c.field.h.size(); ++k)
      if (!std::isnan(c.field.h[k]) && !std::isnan(a.field.h[k]))
        worst = std::max(worst, std::abs(c.field.h[k] - a.field.h[k]));
    EXPECT_LT(worst, 1.0);
  }
}

TEST(PeriodicRidge, ARidgeAcrossTheSeamIsOneRidgeOfTheRightLength) {
  const auto s = parse(scenario_text("seam", 40, 30, true));
  const auto lat = scenario::coarse_lattice(s);
  const double Lx = lat.size_x();
  auto f = [&](double x, double y) {
    double v = 0;
    for (int k = -1; k <= 1; ++k)
      v = std::max(
          v, gaussian_ridge(Lx / 2 - 100 + k * Lx, 10, Lx / 2 + 100 + k * Lx, 10, 12, 10)(x, y));
    return v;
  };
  for (bool graphene : {false, true}) {
    const auto m = measure(graphene ? graphene_sheet(s, f) : coarse_sheet(s, f), s);
    ASSERT_EQ(m.wrinkles.ridges.size(), 1u);
    EXPECT_NEAR(m.wrinkles.ridges[0].length_nm * 10, 200, kSpacing);
    EXPECT_NEAR(m.wrinkles.ridges[0].max_height_A, 12, 0.3);
    EXPECT_NEAR(m.wrinkles.ridges[0].fwhm_nm * 10, kFwhm * 10, kSpacing);
  }
}

}  // namespace
}  // namespace delam::test
