#pragma once
// Scenario texts that several test suites share (one copy, so that a fixture cannot drift apart
// between the tests that rely on it being the same).

namespace delam::test {

/// A 14 x 14 nm open sheet on two 2.4 nm particles 6 nm apart on x, with the adhesion raised to
/// 0.01 eV/A so that a 12,000-step damped run reaches the substrate (compare smoke tests).
inline constexpr const char* kSmokePairScenario = R"(schema = 1
name = "smoke-pair"
description = "reduced two-particle scenario: the sheet reaches the substrate"
[sheet]
size_nm = [14.0, 14.0]
boundary = "open"
[[particles]]
center_nm = [-3.0, 0.0]
diameter_nm = 2.4
[[particles]]
center_nm = [3.0, 0.0]
diameter_nm = 2.4
[coarse]
edge_band_nm = 1.5
adhesion_force = 0.01
)";

/// Two particles of different sizes and one nucleus for a 5 x 5 nm sheet (term and force-field
/// unit tests): TOML tables to append after [sheet].
inline constexpr const char* kParticlesAndNucleus = R"([[particles]]
center_nm = [-1.0, 0.5]
diameter_nm = 1.6
[[particles]]
center_nm = [1.2, -0.4]
diameter_nm = 1.2
[[nuclei]]
from_nm = [-2.0, 1.0]
to_nm = [0.5, 1.8]
width_nm = 0.8
force = 0.01
)";

}  // namespace delam::test
