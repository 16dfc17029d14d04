// The small-sheet cost (issue 24): particle-steps per second of the `damped` loop (lattice
// kernel, velocity Verlet, every fix; one thread) on the two-particle scenario's geometry (two
// 8 nm particles 15 nm apart, open edges) at three sheet sizes: 1,840 particles (40 nm at a
// 10 A lattice, the issue's case), 9,951 and 115,340 (5 A). Medians of 3 rounds, the sizes
// interleaved in each round, and the ratio of each size's rate to the 115 k rate (target: >= 0.5 at
// 10 k).
//
// usage: delam_bench_sheet_sizes [STEPS_AT_115K (default 400)] [ROUNDS (default 3)]
//        delam_bench_sheet_sizes --one SIZE_NM LATTICE_A STEPS   (one run, for callgrind)
// Smaller sheets run proportionally more steps (the same particle-steps per size).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "cpu_name.hpp"
#include "delam/coarse/dynamics.hpp"
#include "delam/scenario/scenario.hpp"

namespace {

using namespace delam;

/// The two-particle geometry (two 8 nm particles 15 nm apart, open edges) on an L x L nm sheet
/// with lattice constant a (A); the other constants are the defaults (the timing does not depend
/// on their values).
scenario::Scenario sheet(double size_nm, double lattice_A) {
  return scenario::parse_scenario(fmt::format(R"(schema = 1
name = "bench-{0}"
[sheet]
size_nm = [{0}, {0}]
boundary = "open"
[[particles]]
center_nm = [-7.5, 0.0]
diameter_nm = 8.0
[[particles]]
center_nm = [7.5, 0.0]
diameter_nm = 8.0
[coarse]
lattice = {1}
)",
                                              size_nm, lattice_A),
                                  "bench.toml");
}

/// Particle-steps per second of `steps` damped steps from the flat start (after 10 warm-up
/// steps), one thread.
double rate(const scenario::Scenario& s, long steps) {
  coarse::System sys = coarse::build_flat_sheet(s);
  coarse::DampedDynamics md(sys, 1);
  md.run(10);
  const auto start = std::chrono::steady_clock::now();
  md.run(steps);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return static_cast<double>(sys.state.x.size()) * static_cast<double>(steps) / seconds;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::strcmp(argv[1], "--one") == 0) {
    const auto s = sheet(std::stod(argv[2]), std::stod(argv[3]));
    const double r = rate(s, std::stol(argv[4]));
    std::printf("%.6g particle-steps/s\n", r);
    return 0;
  }
  const long steps_big = argc > 1 ? std::stol(argv[1]) : 400;
  const int rounds = argc > 2 ? std::stoi(argv[2]) : 3;
  // 40 nm at 10 A: 1,840 particles (issue 24's measurement: two-particles.toml at c = 2);
  // 46.5 nm at 5 A: 9,951; 158 nm at 5 A: 115,340 (bench/coarse_vs_lammps.py's size).
  const std::vector<std::pair<double, double>> sizes = {{40.0, 10.0}, {46.5, 5.0}, {158.0, 5.0}};
  std::vector<scenario::Scenario> scenarios;
  std::vector<long> n, steps;
  for (auto [L, a] : sizes) {
    scenarios.push_back(sheet(L, a));
    n.push_back(scenario::coarse_lattice(scenarios.back()).count());
  }
  for (long p : n) steps.push_back(std::max(1L, steps_big * n.back() / p));
  std::vector<std::vector<double>> rates(sizes.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 0; k < sizes.size(); ++k) rates[k].push_back(rate(scenarios[k], steps[k]));
  fmt::print("CPU: {}; one thread; medians of {} rounds\n", bench::cpu_name(), rounds);
  fmt::print("{:>10} {:>8} {:>16} {:>12} {:>14}\n", "particles", "steps", "M particle-st/s",
             "us per step", "rate / 115 k");
  std::vector<double> med;
  for (auto& v : rates) {
    std::sort(v.begin(), v.end());
    med.push_back(v[v.size() / 2]);
  }
  for (std::size_t k = 0; k < sizes.size(); ++k)
    fmt::print("{:>10} {:>8} {:>16.2f} {:>12.1f} {:>14.2f}\n", n[k], steps[k], med[k] / 1e6,
               1e6 * static_cast<double>(n[k]) / med[k], med[k] / med.back());
  return 0;
}
