#pragma once
// The CPU a benchmark ran on, for its printed header (benchmarks name their machine).
#include <fstream>
#include <string>

namespace delam::bench {

/// The first "model name" of /proc/cpuinfo, or "unknown CPU".
inline std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

}  // namespace delam::bench
