// Times delam's damped dynamics (the `damped` integrator's inner loop) on a scenario's sheet and
// prints one JSON line: particle-steps per second at 1..T threads and the memory per particle.
// Driven by bench/coarse_vs_lammps.py, which runs LAMMPS on the same system for the ratios.
//
// usage: delam_bench_coarse_kernel SCENARIO.toml STEPS MAX_THREADS
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "delam/coarse/dynamics.hpp"
#include "delam/scenario/scenario.hpp"

namespace {

/// Resident set size now, bytes (Linux /proc/self/statm).
double rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * 4096.0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s SCENARIO.toml STEPS MAX_THREADS\n", argv[0]);
    return 2;
  }
  using namespace delam;
  const auto s = scenario::read_scenario(argv[1]);
  const long steps = std::stol(argv[2]);
  const int max_threads = std::stoi(argv[3]);
  const double rss_before = rss_bytes();
  coarse::System sys = coarse::build_flat_sheet(s);
  // The run does not need the index lists: the lattice kernel's topology is implicit.
  coarse::Topology().bonds.swap(sys.topology.bonds);
  sys.topology.quads.clear();
  sys.topology.quads.shrink_to_fit();
  sys.topology.bonds.shrink_to_fit();
  const double n = static_cast<double>(sys.state.x.size());
  std::string rates;
  double rss_run = 0;
  for (int t = 1; t <= max_threads; ++t) {
    coarse::System copy = sys;
    coarse::DampedDynamics md(copy, t);
    md.run(10);  // warm-up
    const auto start = std::chrono::steady_clock::now();
    md.run(steps);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rss_run = std::max(rss_run, rss_bytes());
    rates += fmt::format("{}\"{}\": {:.6g}", rates.empty() ? "" : ", ", t,
                         n * static_cast<double>(steps) / seconds);
  }
  // Memory of one run: the system (AoS x, v, f and the model) plus the dynamics' SoA copies; the
  // benchmark holds two systems (the template and the copy), so count one of them.
  const double per_particle = (rss_run - rss_before - n * 72.0) / n;
  std::printf(
      "{\"particles\": %.0f, \"steps\": %ld, \"particle_steps_per_s\": {%s}, "
      "\"bytes_per_particle\": %.1f}\n",
      n, steps, rates.c_str(), per_particle);
  return 0;
}
