// gnep-bench --cycle: the whole planning cycle on recorded closed-loop states (bench/data/*.jsonl,
// gnep-sim --record-snapshots): each snapshot through the library planner (gnep::plan, built from
// the recording's scenario), beside the set_states and the solve of the played game alone for the
// same cycles (the solve samples the rows it reads), and the previous design's full sampling
// (set_states and every row); allocations counted over the timed loop; steady_clock. plan()'s steps
// (PlanResult::step_ms) per cycle: their percentiles and the slowest cycles made of them.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace bench {

struct CycleOptions {
  std::vector<std::string> files;   // recordings (each: one case, one or more runs)
  std::vector<int> grids{72, 160};  // strategies per agent (gnep::planner_grid)
  long cycles = 0;                  // timed cycles per (file, grid); 0: one pass over the recording
  long warmup = 50;                 // untimed cycles first (caches, the solver's thread awake)
  int threads = 1;                  // solver threads
  int pin_cpu = -1;                 // pin the planning thread to this CPU (sched_setaffinity); -1: no
  bool check_recorded = false;      // first pass at the recording's own grid: Ego's strategies must match
  bool compare_threads = false;     // solve each played game with 1 and 2 threads too (same seed):
                                    // both times, and the two answers must be identical
  int worst_cycles = 5;             // the slowest cycles' plan() by step (PlanResult::step_ms) in the output
  // The worst-case replay (docs/embedded.md): a planning thread as on the car.
  int rt_priority = 0;              // > 0: the planning thread (and a 2-thread solver's worker) at SCHED_FIFO
                                    // this priority, memory locked (mlockall); 0: SCHED_OTHER
  long rest_us = 0;                 // untimed sleep after each cycle [us]: a planner's idle time between
                                    // cycles (keeps a SCHED_FIFO loop under the kernel's RT throttling)
  bool plan_only = false;           // time plan() only: no set_states / solve / full sampling alone between
};

// Runs every (file, grid); prints a table on text and appends one JSON row per (file, grid) to rows.
// Returns an error message (empty on success); *mismatch when check_recorded found a difference.
std::string run_cycle_bench(const CycleOptions& o, std::FILE* text, nlohmann::json* rows, bool* failed);

}  // namespace bench
