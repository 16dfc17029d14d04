// common/vec3.hpp, units.hpp, format.hpp, version.hpp: the vector algebra against hand-computed
// values and identities, the LAMMPS metal constants against the SI definitions (CODATA 2018
// exact values of e, N_A, k_B), the buffer formatter, and the version strings.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "delam/common/format.hpp"
#include "delam/common/units.hpp"
#include "delam/common/vec3.hpp"
#include "delam/common/version.hpp"

namespace delam {
namespace {

TEST(Vec3, ArithmeticDotCrossAndNormByHand) {
  constexpr Vec3 a{1, 2, 3}, b{4, -5, 6};
  static_assert(dot(a, b) == 12);
  static_assert(cross(a, b) == Vec3{27, 6, -13});
  static_assert(a + b == Vec3{5, -3, 9});
  static_assert(a - b == Vec3{-3, 7, -3});
  static_assert(-a == Vec3{-1, -2, -3});
  static_assert(2.0 * a == a * 2.0 && 2.0 * a == Vec3{2, 4, 6});
  static_assert(cross(Vec3{1, 0, 0}, Vec3{0, 1, 0}) == Vec3{0, 0, 1});  // right-handed
  EXPECT_EQ(norm(Vec3{3, 4, 12}), 13.0);
  Vec3 c = a;
  c += b;
  c -= Vec3{1, 1, 1};
  c *= 0.5;
  EXPECT_EQ(c, (Vec3{2, -2, 4}));
}

TEST(Vec3, CrossProductIdentities) {
  // Arbitrary non-special vectors: a x b is normal to both, anticommutes, and obeys
  // Lagrange's identity |a x b|^2 = |a|^2 |b|^2 - (a.b)^2 and the BAC-CAB rule.
  const Vec3 a{0.3, -1.7, 2.2}, b{-4.1, 0.9, 0.35}, c{1.25, 2.5, -0.75};
  const Vec3 axb = cross(a, b);
  EXPECT_NEAR(dot(axb, a), 0, 1e-14);
  EXPECT_NEAR(dot(axb, b), 0, 1e-14);
  EXPECT_EQ(cross(b, a), -axb);
  EXPECT_NEAR(dot(axb, axb), dot(a, a) * dot(b, b) - dot(a, b) * dot(a, b), 1e-12);
  const Vec3 lhs = cross(a, cross(b, c)), rhs = dot(a, c) * b - dot(a, b) * c;
  EXPECT_NEAR(norm(lhs - rhs), 0, 1e-13);
}

TEST(MetalUnits, ConstantsFollowFromTheSiDefinitions) {
  const double e = 1.602176634e-19;  // C (J/eV), exact
  const double na = 6.02214076e23;   // 1/mol, exact
  const double kb = 1.380649e-23;    // J/K, exact
  const double amu = 1e-3 / na;      // kg per g/mol
  // (g/mol)(A/ps)^2 in eV: A/ps = 100 m/s. LAMMPS quotes 8 significant digits.
  EXPECT_NEAR(metal::mvv2e, amu * 100.0 * 100.0 / e, 1e-7 * metal::mvv2e);
  // (eV/A) ps / (g/mol) in A/ps: the inverse.
  EXPECT_NEAR(metal::ftm2v * metal::mvv2e, 1.0, 1e-15);
  EXPECT_NEAR(metal::ftm2v, e / 1e-10 * 1e-12 / amu / 100.0, 1e-7 * metal::ftm2v);
  // eV/A^3 in bar (1 bar = 1e5 Pa).
  EXPECT_NEAR(metal::nktv2p, e / 1e-30 / 1e5, 1e-7 * metal::nktv2p);
  // k_B in eV/K: LAMMPS' value predates the 2019 SI (CODATA 2006), 1.2e-6 relative off.
  EXPECT_NEAR(metal::boltz, kb / e, 2e-6 * metal::boltz);
  EXPECT_EQ(metal::bar_to_GPa, 1e5 / 1e9);
}

TEST(Format, AppendFormatsOntoTheEndOfTheBuffer) {
  fmt::memory_buffer b;
  append(b, "{} = {:.3f}\n", "x", 1.23456);
  append(b, "{:>4d}|", 42);
  EXPECT_EQ(fmt::to_string(b), "x = 1.235\n  42|");
}

TEST(Version, IsMajorMinorPatchAndARevisionIsRecorded) {
  EXPECT_TRUE(std::regex_match(std::string(version()), std::regex(R"(\d+\.\d+\.\d+)")))
      << version();
  EXPECT_FALSE(git_revision().empty());
  EXPECT_EQ(git_revision().find('@'), std::string_view::npos);  // configured, not the template
}

}  // namespace
}  // namespace delam
