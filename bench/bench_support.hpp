// What the benchmarks share: statistics (apps/common/statistics.hpp) and the machine's description
// (the counting allocator is tests/support/counting_allocator.hpp).
#pragma once

#include "statistics.hpp"

#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace bench {

using gnep_stats::Summary;  // apps/common/statistics.hpp: the one percentile definition
using gnep_stats::summarize;

inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

inline int cores() { return static_cast<int>(std::thread::hardware_concurrency()); }

}  // namespace bench
