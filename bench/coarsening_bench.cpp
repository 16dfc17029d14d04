// What coarsening buys (issue 24): physical time simulated per wall second by the `damped` loop
// (lattice kernel, velocity Verlet, every fix; one thread) on one >= 400 nm sheet at
// [coarse] coarsening c = 1, 2, 4 (a' = 5, 10, 20 A). At c the sheet has ~N/c^2 particles and the
// step is c dt (coarse::derive_constants), so the ideal gain is c^3 (8x, 64x); the target is
// >= 30x at c = 4. Geometry: the four-particle layout of Fig. 5 at s = 60 nm (8 nm particles,
// open edges), so every fix is active. Medians of `rounds` rounds, the rungs interleaved in each
// round; steps per rung scaled so every rung does about the same particle-steps.
//
// usage: delam_bench_coarsening [SIZE_NM (default 400)] [STEPS_AT_C1 (default 60)] [ROUNDS (default
// 3)] Prints per rung: particles, steps, dt (fs), wall per step, ps simulated per wall second, and
// the gain against c = 1; and the machine's CPU name.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "cpu_name.hpp"
#include "delam/coarse/constants.hpp"
#include "delam/coarse/dynamics.hpp"
#include "delam/scenario/scenario.hpp"

namespace {

using namespace delam;

/// The L x L nm open sheet with the four 8 nm particles of Fig. 5 at s = 60 nm (a 60 x 63 nm
/// rectangle centred at (2.7, -1.9) nm), [coarse] at the paper's values, coarsening c.
scenario::Scenario sheet(double size_nm, int c) {
  return scenario::parse_scenario(fmt::format(R"(schema = 1
name = "bench-coarsening-{1}"
[sheet]
size_nm = [{0}, {0}]
boundary = "open"
[[particles]]
center_nm = [-27.3, -33.4]
diameter_nm = 8.0
[[particles]]
center_nm = [32.7, -33.4]
diameter_nm = 8.0
[[particles]]
center_nm = [-27.3, 29.6]
diameter_nm = 8.0
[[particles]]
center_nm = [32.7, 29.6]
diameter_nm = 8.0
[coarse]
coarsening = {1}
)",
                                              size_nm, c),
                                  "bench.toml");
}

struct Rung {
  int c = 1;
  scenario::Scenario model;  ///< coarse::coarsened(sheet): what `delam coarse run` builds
  long particles = 0;
  long steps = 0;
  double dt_ps = 0;
  std::vector<double> seconds_per_step;
};

/// Wall seconds per damped step over `steps` steps from the flat start (after 5 warm-up steps).
double seconds_per_step(const scenario::Scenario& s, long steps) {
  coarse::System sys = coarse::build_flat_sheet(s);
  coarse::DampedDynamics md(sys, 1);
  md.run(5);
  const auto start = std::chrono::steady_clock::now();
  md.run(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
         static_cast<double>(steps);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const double size_nm = argc > 1 ? std::stod(argv[1]) : 400.0;
  const long steps_c1 = argc > 2 ? std::stol(argv[2]) : 60;
  const int rounds = argc > 3 ? std::stoi(argv[3]) : 3;
  std::vector<Rung> rungs;
  for (int c : {1, 2, 4}) {
    Rung r;
    r.c = c;
    const scenario::Scenario input = sheet(size_nm, c);
    r.model = coarse::coarsened(input);
    r.dt_ps = coarse::derive_constants(input).timestep;
    r.particles = scenario::coarse_lattice(r.model).count();
    rungs.push_back(std::move(r));
  }
  for (Rung& r : rungs) r.steps = std::max(1L, steps_c1 * rungs.front().particles / r.particles);
  for (int k = 0; k < rounds; ++k)
    for (Rung& r : rungs) r.seconds_per_step.push_back(seconds_per_step(r.model, r.steps));
  fmt::print("CPU: {}; one thread; {} x {} nm sheet; medians of {} rounds\n", bench::cpu_name(),
             size_nm, size_nm, rounds);
  fmt::print("{:>3} {:>10} {:>7} {:>8} {:>14} {:>16} {:>14}\n", "c", "particles", "steps",
             "dt (fs)", "ms per step", "ps per wall s", "gain vs c = 1");
  const double base = rungs.front().dt_ps / median(rungs.front().seconds_per_step);
  for (const Rung& r : rungs) {
    const double per_step = median(r.seconds_per_step);
    const double ps_per_s = r.dt_ps / per_step;
    fmt::print("{:>3} {:>10} {:>7} {:>8.2f} {:>14.3f} {:>16.4f} {:>14.1f}\n", r.c, r.particles,
               r.steps, r.dt_ps * 1e3, per_step * 1e3, ps_per_s, ps_per_s / base);
  }
  return 0;
}
