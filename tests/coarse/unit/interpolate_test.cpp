// A sheet state carried from one lattice to another (`delam coarse run --from`): the identity on
// the same lattice, exact for affine fields, second order for smooth ones, and the coverage check.
#include "delam/coarse/interpolate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace delam::coarse {
namespace {

scenario::SheetLattice lattice(double a, int nx, int ny, bool periodic = false) {
  scenario::SheetLattice l;
  l.a = a, l.nx = nx, l.ny = ny, l.periodic = periodic;
  return l;
}

/// The lattice's flat positions displaced by field(R) (R: the flat position, z = 0).
template <class F>
std::vector<Vec3> displaced(const scenario::SheetLattice& l, F field) {
  std::vector<Vec3> x(static_cast<std::size_t>(l.count()));
  for (int j = 0; j < l.ny; ++j)
    for (int i = 0; i < l.nx; ++i) {
      const Vec3 r = l.position(i, j, 0);
      x[static_cast<std::size_t>(l.index(i, j))] = r + field(r);
    }
  return x;
}

TEST(Interpolate, ALatticeOntoItselfIsTheIdentity) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (bool periodic : {false, true}) {
    const auto l = lattice(5.0, 24, 20, periodic);
    const auto x = displaced(l, [&](const Vec3&) { return Vec3{u(rng), u(rng), 5 + u(rng)}; });
    const InterpolatedState st = interpolate_sheet(l, x, l, l.a);
    ASSERT_FALSE(st.gap);
    ASSERT_EQ(st.x.size(), x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      // P + (x - R) with P = R: the identity up to the rounding of one subtraction and one add.
      EXPECT_NEAR(st.x[i].x, x[i].x, 1e-13 * (1 + std::abs(x[i].x))) << i;
      EXPECT_NEAR(st.x[i].y, x[i].y, 1e-13 * (1 + std::abs(x[i].y))) << i;
      EXPECT_EQ(st.x[i].z, x[i].z) << i;  // weights exactly (1, 0, 0)
    }
  }
}

TEST(Interpolate, AnAffineFieldIsCarriedExactlyOntoAFinerLattice) {
  // 10 A -> 5 A on the same 20 x 17.3 nm sheet: u = (0.01 x - 0.02 y, 0.03 x, 4 + 0.05 x - 0.1 y).
  const auto coarse = lattice(10.0, 20, 20), fine = lattice(5.0, 40, 40);
  auto field = [](const Vec3& r) {
    return Vec3{0.01 * r.x - 0.02 * r.y, 0.03 * r.x, 4 + 0.05 * r.x - 0.1 * r.y};
  };
  const InterpolatedState st = interpolate_sheet(coarse, displaced(coarse, field), fine, 10.0);
  ASSERT_FALSE(st.gap);
  int inside = 0;
  for (int j = 0; j < fine.ny; ++j)
    for (int i = 0; i < fine.nx; ++i) {
      const Vec3 r = fine.position(i, j, 0);
      // Inside the coarse sheet's triangles (away from its zig-zag edges): exact.
      if (std::abs(r.x) > coarse.xmax() - coarse.a || std::abs(r.y) > coarse.ymax()) continue;
      ++inside;
      const Vec3 want = r + field(r), got = st.x[static_cast<std::size_t>(fine.index(i, j))];
      EXPECT_NEAR(got.x, want.x, 1e-11);
      EXPECT_NEAR(got.y, want.y, 1e-11);
      EXPECT_NEAR(got.z, want.z, 1e-11);
    }
  EXPECT_GT(inside, 1000);
}

TEST(Interpolate, ASmoothFieldIsSecondOrderInTheSourceSpacing) {
  // z = 5 cos(2 pi x / L): P1 interpolation error <= a^2 max|z''| / 8 per direction; halving
  // the source spacing cuts the largest error by about 4.
  const double L = 200.0;
  auto field = [&](const Vec3& r) { return Vec3{0, 0, 5 * std::cos(2 * M_PI * r.x / L)}; };
  const auto fine = lattice(2.5, 80, 92);
  double err[2];
  int k = 0;
  for (double a : {10.0, 5.0}) {
    const auto src = lattice(a, static_cast<int>(std::lround(L / a)),
                             static_cast<int>(std::lround(L / (a * std::sqrt(3) / 2))));
    const InterpolatedState st = interpolate_sheet(src, displaced(src, field), fine, a);
    ASSERT_FALSE(st.gap);
    double e = 0;
    for (int j = 0; j < fine.ny; ++j)
      for (int i = 0; i < fine.nx; ++i) {
        const Vec3 r = fine.position(i, j, 0);
        if (std::abs(r.x) > src.xmax() - a || std::abs(r.y) > src.ymax()) continue;
        e = std::max(e, std::abs(st.x[static_cast<std::size_t>(fine.index(i, j))].z - field(r).z));
      }
    const double bound = a * a * 5 * std::pow(2 * M_PI / L, 2) / 8;
    EXPECT_LT(e, 1.5 * bound) << "a = " << a;
    err[k++] = e;
  }
  EXPECT_GT(err[0] / err[1], 3.0);
  EXPECT_LT(err[0] / err[1], 5.0);
}

TEST(Interpolate, ASheetThatDoesNotCoverTheTargetIsAGap) {
  const auto small = lattice(10.0, 10, 10), big = lattice(5.0, 40, 40);
  const InterpolatedState st = interpolate_sheet(small,
                                                 displaced(small,
                                                           [](const Vec3&) {
                                                             return Vec3{0, 0, 3};
                                                           }),
                                                 big, 10.0);
  ASSERT_TRUE(st.gap);
  EXPECT_GT(st.gap->distance, 10.0);
  EXPECT_TRUE(st.x.empty());
  EXPECT_NE(sheets_compatible(lattice(5, 10, 10, true), lattice(5, 10, 10, false)), "");
  EXPECT_NE(sheets_compatible(lattice(5, 10, 10, true), lattice(5, 12, 10, true)), "");
  EXPECT_EQ(sheets_compatible(lattice(10, 10, 10, true), lattice(5, 20, 20, true)), "");
}

}  // namespace
}  // namespace delam::coarse
