// What the benchmarks share: statistics (apps/common/statistics.hpp) and the machine's description
// (the counting allocator is tests/support/counting_allocator.hpp).
#pragma once

#include "statistics.hpp"

#include <sched.h>
#include <time.h>

#include <cerrno>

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

// The calling thread on one CPU (sched_setaffinity); false (errno set) if refused.
inline bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0;
}

// The calling thread's CPU mask, to be restored by restore_mask (e.g. before making a solver whose
// worker thread would otherwise inherit a pinned caller's single CPU and run nothing in parallel).
struct CpuMask {
  cpu_set_t set;
  bool ok = false;
};
inline CpuMask current_mask() {
  CpuMask m;
  CPU_ZERO(&m.set);
  m.ok = sched_getaffinity(0, sizeof m.set, &m.set) == 0;
  return m;
}
inline bool restore_mask(const CpuMask& m) { return !m.ok || sched_setaffinity(0, sizeof m.set, &m.set) == 0; }
// make() — something that starts a solver's worker thread — on the thread's `unpinned` mask, then
// the thread back on `cpu` (< 0: not pinned): the worker keeps the mask it was made with.
template <class Make>
auto made_unpinned(const CpuMask& unpinned, int cpu, Make&& make) {
  restore_mask(unpinned);
  auto made = make();
  if (cpu >= 0) pin_to(cpu);
  return made;
}

// The calling thread at SCHED_FIFO `priority` (1..99), or back to SCHED_OTHER for 0; false (errno
// set) if refused (no CAP_SYS_NICE / RLIMIT_RTPRIO).
inline bool set_fifo_self(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  return sched_setscheduler(0, priority > 0 ? SCHED_FIFO : SCHED_OTHER, &p) == 0;
}

// An untimed sleep of `us` microseconds (CLOCK_MONOTONIC; resumed after a signal): a planner's idle
// time between cycles, which keeps a SCHED_FIFO loop from starving the CPU's kernel threads.
inline void rest_us(long us) {
  if (us <= 0) return;
  timespec ts{static_cast<time_t>(us / 1000000), static_cast<long>(us % 1000000) * 1000};
  while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &ts) == EINTR) {
  }
}

}  // namespace bench
