// The ceilings of a roofline for the coarse kernel on this CPU, measured, one thread: the
// throughput of double-precision fused multiply-adds, divisions and square roots in the SIMD
// width the kernel is compiled for (-march=native, as delam_coarse), and the memory bandwidth of
// a STREAM-like triad. Prints one JSON line. CPU time (CLOCK_THREAD_CPUTIME_ID), so that a
// shared machine slows the wall clock but not the figures (it cannot stop cache sharing).
//
// usage: delam_bench_cpu_peaks [SECONDS_PER_TEST]   (default 0.5)
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Runs body(reps) with reps doubled until it takes at least `seconds` of CPU time; returns
/// operations per second given ops(reps).
template <class Body, class Ops>
double rate(double seconds, Body body, Ops ops) {
  for (long reps = 1;; reps *= 2) {
    const double t0 = cpu_seconds();
    body(reps);
    const double t = cpu_seconds() - t0;
    if (t >= seconds) return ops(reps) / t;
  }
}

volatile double sink;  // keeps results alive

constexpr int kChains = 16;  // independent FMA chains per lane: enough to hide the latency
constexpr int kLanes = 8;
constexpr int kL1 = 1024;  // doubles per array in the divide/sqrt tests (8 KB: L1 resident)

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.5;

  // FMA: kChains x kLanes independent accumulators, a = a * b + c.
  const double fma_flops = rate(
      seconds,
      [](long reps) {
        double acc[kChains][kLanes];
        for (int c = 0; c < kChains; ++c)
          for (int l = 0; l < kLanes; ++l) acc[c][l] = 1.0 + 1e-3 * (c * kLanes + l);
        const double b = 0.999999, d = 1e-7;
        for (long r = 0; r < reps * 1024; ++r)
          for (int c = 0; c < kChains; ++c)
#pragma omp simd
            for (int l = 0; l < kLanes; ++l) acc[c][l] = acc[c][l] * b + d;
        double s = 0;
        for (auto& row : acc)
          for (double v : row) s += v;
        sink = s;
      },
      [](long reps) { return 2.0 * kChains * kLanes * 1024.0 * static_cast<double>(reps); });

  // The operands change with r, so that the loops cannot be hoisted out of the repetition.
  std::vector<double> x(kL1), y(kL1);
  for (int i = 0; i < kL1; ++i) x[i] = 1.0 + 1e-4 * i;
  const double div_rate = rate(
      seconds,
      [&](long reps) {
        for (long r = 0; r < reps * 64; ++r) {
#pragma omp simd
          for (int i = 0; i < kL1; ++i) y[i] = (1.5 + static_cast<double>(r)) / x[i];
          sink = y[static_cast<std::size_t>(r) % kL1];
        }
      },
      [](long reps) { return 64.0 * kL1 * static_cast<double>(reps); });
  const double sqrt_rate = rate(
      seconds,
      [&](long reps) {
        for (long r = 0; r < reps * 64; ++r) {
#pragma omp simd
          for (int i = 0; i < kL1; ++i) y[i] = std::sqrt(x[i] + static_cast<double>(r));
          sink = y[static_cast<std::size_t>(r) % kL1];
        }
      },
      [](long reps) { return 64.0 * kL1 * static_cast<double>(reps); });

  // Triad a = b + s c over 3 x 128 MB (far beyond the caches); 32 bytes per element move
  // (read b, c; write a, and read a for the write-allocate).
  const std::size_t n = std::size_t{16} << 20;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double triad_bytes = rate(
      seconds,
      [&](long reps) {
        for (long r = 0; r < reps; ++r) {
#pragma omp simd
          for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
          sink = a[static_cast<std::size_t>(r) % n];
        }
      },
      [&](long reps) { return 32.0 * static_cast<double>(n) * static_cast<double>(reps); });

  std::printf(
      "{\"fma_gflops\": %.3g, \"div_per_ns\": %.3g, \"sqrt_per_ns\": %.3g, "
      "\"triad_gb_per_s\": %.3g}\n",
      fma_flops * 1e-9, div_rate * 1e-9, sqrt_rate * 1e-9, triad_bytes * 1e-9);
  return 0;
}
