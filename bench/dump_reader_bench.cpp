// Times delam's LAMMPS dump reader on one file: the selected frame parsed (every column) and its
// positions sorted by id in Cartesian coordinates. Prints one JSON object; driven side by side
// with MDAnalysis and ase by bench/dump_reader_bench.py.
//
//   delam_bench_dump_reader FILE [--repeat N] [--threads T] [--columns x,y,z]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "delam/common/error.hpp"
#include "delam/io/lammps_dump.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} FILE [--repeat N] [--threads T] [--columns a,b,c]\n", argv[0]);
    return 2;
  }
  std::string file = argv[1];
  int repeat = 5;
  delam::io::DumpReadOptions opt;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc)
      repeat = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc)
      opt.threads = std::atoi(argv[++i]);
    else if (a == "--columns" && i + 1 < argc) {
      std::string list = argv[++i];
      std::size_t s = 0;
      while (s <= list.size()) {
        std::size_t e = list.find(',', s);
        if (e == std::string::npos) e = list.size();
        if (e > s) opt.columns.push_back(list.substr(s, e - s));
        s = e + 1;
      }
    } else {
      fmt::print(stderr, "unknown argument {}\n", a);
      return 2;
    }
  }
  try {
    std::vector<double> times, cpu;
    auto cpu_now = [] {
      timespec ts{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    std::size_t atoms = 0;
    double checksum = 0;
    for (int r = 0; r < repeat; ++r) {
      const double c0 = cpu_now();
      const auto t0 = std::chrono::steady_clock::now();
      const delam::io::DumpFrame frame = delam::io::read_dump_frame(file, opt);
      const delam::io::DumpPositions pos = delam::io::dump_positions(frame);
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double>(t1 - t0).count());
      cpu.push_back(cpu_now() - c0);
      atoms = pos.x.size();
      checksum = pos.x.front().x + pos.x.back().z;
    }
    std::sort(times.begin(), times.end());
    std::sort(cpu.begin(), cpu.end());
    fmt::print(
        "{{\"reader\": \"delam\", \"atoms\": {}, \"threads\": {}, \"repeat\": {}, \"min_s\": "
        "{:.6f}, "
        "\"median_s\": {:.6f}, \"cpu_min_s\": {:.6f}, \"checksum\": {}}}\n",
        atoms, opt.threads, repeat, times.front(), times[times.size() / 2], cpu.front(), checksum);
  } catch (const delam::Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
